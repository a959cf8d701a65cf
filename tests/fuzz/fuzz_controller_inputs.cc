// The controller's inputs from the wire: Measurement, Disturbance, SetPoint and
// OperatorCommand records, decoded as Fast DDS's readers decode them, handed over as the DDS
// port hands them (controller::Deliver) to a Wood-Berry loop, triggered or clocked.
//
// Beyond crashes and sanitizer reports, it checks after every record:
// - every answer the loop publishes is finite (u, its split, d̂, the set point, the scales);
// - an input that got no answer leaves the network's weights as they were, bit for bit
//   (only an answered sample learns; RESET_WEIGHTS is the one command that may change them).
// SAVE_WEIGHTS records are skipped: their argument is a file path, and a fuzzer must not
// write files where its input says (the command's trust is issue-tracker matter: security).
#include <spdlog/spdlog.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "controller/app/control_adapter.h"
#include "controller/app/loop_instance.h"
#include "disturbancePubSubTypes.h"
#include "measurementPubSubTypes.h"
#include "operator_commandPubSubTypes.h"
#include "set_pointPubSubTypes.h"
#include "tests/controller/wood_berry_fixture.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/wire_records.h"

namespace neurodmc::fuzz {
namespace {

using controller::LoopReport;

constexpr char kLoopId[] = "fuzz";

// Record topics (the first byte of a record, modulo 5).
enum Topic : std::uint8_t { kMeasurement, kDisturbance, kSetPoint, kCommand, kTick };

bool AllFinite(const std::vector<double>& values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

void ExpectFiniteAnswer(const LoopReport& r) {
  NEURODMC_FUZZ_EXPECT(AllFinite(r.u) && AllFinite(r.u_dmc) && AllFinite(r.u_network),
                       "a published control is finite");
  NEURODMC_FUZZ_EXPECT(AllFinite(r.delta_u_model) && AllFinite(r.delta_u_disturbance) &&
                           AllFinite(r.disturbance_estimate) && AllFinite(r.setpoint),
                       "a published status is finite");
  NEURODMC_FUZZ_EXPECT(AllFinite(r.network_output_scale) && AllFinite(r.network_input_scale),
                       "the published scales are finite");
  NEURODMC_FUZZ_EXPECT(std::isfinite(r.training_error), "the published training error is finite");
  NEURODMC_FUZZ_EXPECT(std::isfinite(r.sample_time), "the published sample time is finite");
  NEURODMC_FUZZ_EXPECT(r.u.size() == 2, "a control carries one value per MV");
}

bool SameWeights(const std::optional<learner::Mlp>& a, const std::optional<learner::Mlp>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  for (std::size_t m = 0; m < a->weights().size(); ++m) {
    // Bitwise: a NaN weight must not compare unequal to itself and hide nothing either.
    const Eigen::MatrixXd& x = a->weights()[m];
    const Eigen::MatrixXd& y = b->weights()[m];
    if (x.size() != y.size() ||
        std::memcmp(x.data(), y.data(), sizeof(double) * static_cast<std::size_t>(x.size())) != 0)
      return false;
  }
  return true;
}

// The transport's receiver, as the application routes it (by loop id), on a fake clock.
class Harness final : public controller::ControllerPort::Receiver {
 public:
  explicit Harness(controller::LoopInstance* loop) : loop_(loop) {}

  void OnMeasurement(std::string_view loop_id, std::uint64_t sequence_number, double sample_time,
                     const Eigen::Ref<const Eigen::VectorXd>& values,
                     const Eigen::Ref<const Eigen::VectorXd>& applied_u) override {
    if (loop_id != kLoopId) return;
    now_s_ += 1.0;
    Answered(
        loop_->OnMeasurement(sequence_number, sample_time, values, applied_u, now_s_, &report_));
  }
  void OnDisturbance(std::string_view loop_id, std::uint64_t sequence_number,
                     const Eigen::Ref<const Eigen::VectorXd>& values) override {
    if (loop_id != kLoopId) return;
    Answered(loop_->OnDisturbance(sequence_number, values, now_s_, &report_));
  }
  void OnSetPoint(std::string_view loop_id,
                  const Eigen::Ref<const Eigen::VectorXd>& values) override {
    if (loop_id == kLoopId) static_cast<void>(loop_->OnSetPoint(values));
  }
  void OnCommand(std::string_view loop_id, const controller::LoopCommand& command) override {
    if (loop_id != kLoopId || command.kind == controller::LoopCommand::Kind::kSaveWeights) return;
    loop_->OnCommand(command);
    weights_may_change_ = command.kind == controller::LoopCommand::Kind::kResetWeights;
  }
  void OnRunEnded(std::string_view) override {}
  void OnOtherController(std::string_view, const controller::OtherControllerStatus&,
                         const std::string&) override {}

  void Tick() {
    now_s_ += 1.0;
    Answered(loop_->Tick(now_s_, &report_));
  }
  // Whether the record just handled could change the weights (an answer or a reset).
  bool TakeWeightsMayChange() {
    const bool may = weights_may_change_;
    weights_may_change_ = false;
    return may;
  }

 private:
  void Answered(bool answered) {
    if (!answered) return;
    ExpectFiniteAnswer(report_);
    loop_->PrepareNextSample();
    weights_may_change_ = true;
  }

  controller::LoopInstance* loop_;
  LoopReport report_;
  double now_s_ = 0.0;
  bool weights_may_change_ = false;
};

// One loop per input, from one node built once (building the DMC is the costly part).
std::unique_ptr<controller::LoopInstance> FreshLoop(bool clocked) {
  static const controller::ControllerNode prototype(testing::WoodBerryNeuralDmc(true), true);
  std::optional<controller::ClockedInputs> inputs;
  if (clocked) inputs.emplace(2, 1, 2.5, 2.5);
  controller::LoopSettings settings{kLoopId, "", 0, 1, 0.01, false, {}, {}};
  return std::make_unique<controller::LoopInstance>(std::move(settings), prototype,
                                                    std::move(inputs));
}

}  // namespace
}  // namespace neurodmc::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);  // every rejected input is logged: silence, speed
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace neurodmc::fuzz;
  if (size == 0) return 0;
  const bool clocked = (data[0] & 1) != 0;
  std::unique_ptr<neurodmc::controller::LoopInstance> loop = FreshLoop(clocked);
  Harness harness(loop.get());
  for (const WireRecord& record : SplitRecords(data + 1, size - 1)) {
    const std::optional<neurodmc::learner::Mlp> before = loop->CopyNetwork();
    switch (record.topic % 5) {
      case kMeasurement: {
        neurodmc::Measurement m;
        if (Decode<neurodmc::MeasurementPubSubType>(record, &m))
          neurodmc::controller::Deliver(m, &harness);
        break;
      }
      case kDisturbance: {
        neurodmc::Disturbance d;
        if (Decode<neurodmc::DisturbancePubSubType>(record, &d))
          neurodmc::controller::Deliver(d, &harness);
        break;
      }
      case kSetPoint: {
        neurodmc::SetPoint s;
        if (Decode<neurodmc::SetPointPubSubType>(record, &s))
          neurodmc::controller::Deliver(s, &harness);
        break;
      }
      case kCommand: {
        neurodmc::OperatorCommand c;
        if (Decode<neurodmc::OperatorCommandPubSubType>(record, &c))
          neurodmc::controller::Deliver(c, &harness);
        break;
      }
      default:
        harness.Tick();
        break;
    }
    if (!harness.TakeWeightsMayChange()) {
      NEURODMC_FUZZ_EXPECT(SameWeights(before, loop->CopyNetwork()),
                           "an input without an answer leaves the weights as they were");
    }
  }
  return 0;
}
