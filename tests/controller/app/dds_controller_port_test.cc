// The controller's DDS adapter in one process: samples from a peer participant reach the
// receiver with their loop id, and answers reach the peer's readers.
#include "controller/app/dds_controller_port.h"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "idl/learning_warnings.h"
#include "idl/writer_id.h"
#include "learner/learning_watch.h"
#include "tests/idl/test_support.h"
#include "tests/support/test_domain.h"
#include "tests/support/wait_until.h"

namespace neurodmc::controller {
namespace {

using namespace std::chrono_literals;
using dds::testing::Inbox;

struct Received {
  std::string kind;
  std::string loop_id;
  std::uint64_t sequence_number = 0;
  double sample_time = 0.0;
  std::vector<double> values;
  std::optional<LoopCommand> command;
  std::vector<double> applied_u;
};

class Recorder : public ControllerPort::Receiver {
 public:
  void OnMeasurement(std::string_view loop_id, std::uint64_t k, double t,
                     const Eigen::Ref<const Eigen::VectorXd>& v,
                     const Eigen::Ref<const Eigen::VectorXd>& applied) override {
    inbox.Push({"measurement", std::string(loop_id), k, t, Copy(v), std::nullopt, Copy(applied)});
  }
  void OnDisturbance(std::string_view loop_id, std::uint64_t k,
                     const Eigen::Ref<const Eigen::VectorXd>& v) override {
    inbox.Push({"disturbance", std::string(loop_id), k, 0.0, Copy(v), std::nullopt, {}});
  }
  void OnSetPoint(std::string_view loop_id, const Eigen::Ref<const Eigen::VectorXd>& v) override {
    inbox.Push({"setpoint", std::string(loop_id), 0, 0.0, Copy(v), std::nullopt, {}});
  }
  void OnCommand(std::string_view loop_id, const LoopCommand& command) override {
    inbox.Push({"command", std::string(loop_id), 0, 0.0, {}, command, {}});
  }
  void OnRunEnded(std::string_view loop_id) override {
    inbox.Push({"run ended", std::string(loop_id), 0, 0.0, {}, std::nullopt, {}});
  }
  void OnOtherController(std::string_view loop_id, const OtherControllerStatus& other,
                         const std::string& own) override {
    inbox.Push({"other " + other.writer + (other.writer == own ? " (own!)" : ""),
                std::string(loop_id),
                other.samples,
                0.0,
                {},
                std::nullopt,
                {}});
  }
  Inbox<Received> inbox;

 private:
  static std::vector<double> Copy(const Eigen::Ref<const Eigen::VectorXd>& v) {
    return {v.data(), v.data() + v.size()};
  }
};

const Received* Find(const std::vector<Received>& items, const std::string& kind) {
  for (const Received& r : items) {
    if (r.kind == kind) return &r;
  }
  return nullptr;
}

TEST(DdsControllerPortTest, HandsEverySampleToTheReceiverAndPublishesTheAnswers) {
  const std::string loop = neurodmc::testing::TestLoopId("port");
  dds::Participant controller_side(neurodmc::testing::TestDomain());
  dds::Participant plant_side(neurodmc::testing::TestDomain());
  DdsControllerPort port(controller_side);
  Recorder recorder;
  port.Open(&recorder);

  dds::TypedWriter<neurodmc::Measurement> measurements(plant_side);
  dds::TypedWriter<neurodmc::Disturbance> disturbances(plant_side);
  dds::TypedWriter<neurodmc::SetPoint> setpoints(plant_side);
  dds::TypedWriter<neurodmc::OperatorCommand> commands(plant_side);
  Inbox<neurodmc::ControlAction> controls;
  Inbox<neurodmc::ControllerStatus> statuses;
  dds::ReaderOptions<neurodmc::ControlAction> on_control;
  on_control.on_sample = [&](const neurodmc::ControlAction& c, const auto&) { controls.Push(c); };
  dds::ReaderOptions<neurodmc::ControllerStatus> on_status;
  on_status.on_sample = [&](const neurodmc::ControllerStatus& s, const auto&) { statuses.Push(s); };
  dds::TypedReader<neurodmc::ControlAction> control_reader(plant_side, on_control);
  dds::TypedReader<neurodmc::ControllerStatus> status_reader(plant_side, on_status);
  ASSERT_TRUE(measurements.WaitForMatch(10s) && disturbances.WaitForMatch(10s) &&
              setpoints.WaitForMatch(10s) && commands.WaitForMatch(10s) &&
              control_reader.WaitForMatch(10s) && status_reader.WaitForMatch(10s));

  neurodmc::Measurement m;
  m.loop_id(loop);
  m.sequence_number(3);
  m.sample_time(9.0);
  m.values({96.1, 0.5});
  ASSERT_TRUE(measurements.Write(m));
  neurodmc::Disturbance d;
  d.loop_id(loop);
  d.sequence_number(3);
  d.values({2.45});
  ASSERT_TRUE(disturbances.Write(d));
  neurodmc::SetPoint s;
  s.loop_id(loop);
  s.values({96.25, 0.5});
  ASSERT_TRUE(setpoints.Write(s));
  neurodmc::OperatorCommand c;
  c.loop_id(loop);
  c.id(5);
  c.command(neurodmc::SAVE_WEIGHTS);
  c.argument("w.txt");
  ASSERT_TRUE(commands.Write(c));
  ASSERT_TRUE(recorder.inbox.WaitFor(4, 10s));
  const std::vector<Received> got = recorder.inbox.items();
  const Received* measurement = Find(got, "measurement");
  ASSERT_NE(measurement, nullptr);
  EXPECT_EQ(measurement->loop_id, loop);
  EXPECT_EQ(measurement->sequence_number, 3u);
  EXPECT_EQ(measurement->sample_time, 9.0);
  EXPECT_EQ(measurement->values, (std::vector<double>{96.1, 0.5}));
  const Received* disturbance = Find(got, "disturbance");
  ASSERT_NE(disturbance, nullptr);
  EXPECT_EQ(disturbance->values, (std::vector<double>{2.45}));
  const Received* setpoint = Find(got, "setpoint");
  ASSERT_NE(setpoint, nullptr);
  EXPECT_EQ(setpoint->values, (std::vector<double>{96.25, 0.5}));
  const Received* command = Find(got, "command");
  ASSERT_NE(command, nullptr);
  ASSERT_TRUE(command->command.has_value());
  EXPECT_EQ(command->command->kind, LoopCommand::Kind::kSaveWeights);
  EXPECT_EQ(command->command->id, 5u);
  EXPECT_EQ(command->command->argument, "w.txt");
  EXPECT_EQ(Find(got, "run ended"), nullptr);
  // The plant's end of its run (a disposed measurement instance) comes after its samples.
  ASSERT_TRUE(measurements.Dispose(m));
  ASSERT_TRUE(recorder.inbox.WaitFor(5, 10s));
  const std::vector<Received> after_the_end = recorder.inbox.items();
  const Received* ended = Find(after_the_end, "run ended");
  ASSERT_NE(ended, nullptr);
  EXPECT_EQ(ended->loop_id, loop);

  LoopReport report;
  report.loop_id = loop;
  report.publish_control = true;
  report.sequence_number = 3;
  report.sample_time = 9.0;
  report.u = {1.9, 1.7};
  report.u_dmc = {-0.05, 0.01};
  report.u_network = {0.0, -0.01};
  report.setpoint = {96.25, 0.5};
  report.accepted = true;
  report.counters = {1, 0, 0};
  report.counters.rollbacks = 1;
  report.counters.qp_failures = 2;
  report.learning_paused = true;
  report.learning_warnings = learner::kOutputAtBound;
  report.network_output_at_bound = {false, true};
  report.network_output_scale = {0.5, 0.002};
  report.network_input_scale = {0.25};
  port.Publish(report);
  report.publish_control = false;  // a status alone
  report.sequence_number = 4;
  port.Publish(report);
  ASSERT_TRUE(statuses.WaitFor(2, 10s));
  ASSERT_TRUE(controls.WaitFor(1, 10s));
  EXPECT_TRUE(port.Flush(5s));
  const auto control = controls.items();
  ASSERT_EQ(control.size(), 1u) << "the second answer had no control";
  EXPECT_EQ(control[0].loop_id().to_string(), loop);
  EXPECT_EQ(control[0].sequence_number(), 3u);
  EXPECT_EQ(control[0].u(), (std::vector<double>{1.9, 1.7}));
  const auto status = statuses.items();
  EXPECT_EQ(status[0].setpoint(), (std::vector<double>{96.25, 0.5}));
  EXPECT_TRUE(status[0].accepted());
  // The supervisor's, the limits' and the learning watch's fields, and the learner's scales,
  // across the wire.
  EXPECT_TRUE(status[0].learning_paused());
  EXPECT_EQ(status[0].rollbacks(), 1u);
  EXPECT_EQ(status[0].qp_failures(), 2u);
  EXPECT_EQ(status[0].learning_warnings(), dds::kOutputAtBoundWarning);
  EXPECT_EQ(status[0].network_output_at_bound(), (std::vector<bool>{false, true}));
  EXPECT_EQ(status[0].network_output_scale(), (std::vector<double>{0.5, 0.002}));
  EXPECT_EQ(status[0].network_input_scale(), (std::vector<double>{0.25}));
  EXPECT_EQ(status[1].sequence_number(), 4u);

  // Its own statuses are no other controller; another writer's status of the loop is.
  dds::TypedWriter<neurodmc::ControllerStatus> second_controller(plant_side);
  ASSERT_TRUE(second_controller.WaitForMatch(10s, 2));  // ours and the plant side's reader
  neurodmc::ControllerStatus theirs;
  theirs.loop_id(loop);
  theirs.samples(7);
  ASSERT_TRUE(second_controller.Write(theirs));
  ASSERT_TRUE(neurodmc::testing::WaitUntil(
      [&] {
        for (const Received& r : recorder.inbox.items()) {
          if (r.kind.rfind("other ", 0) == 0) return true;
        }
        return false;
      },
      10s));
  std::vector<Received> others;
  for (const Received& r : recorder.inbox.items()) {
    if (r.kind.rfind("other ", 0) == 0) others.push_back(r);
  }
  ASSERT_EQ(others.size(), 1u) << "its own statuses were taken for another controller's";
  EXPECT_EQ(others[0].kind,
            "other " + dds::WriterId(second_controller.native()->get_instance_handle()));
  EXPECT_EQ(others[0].loop_id, loop);
  EXPECT_EQ(others[0].sequence_number, 7u);  // the other's samples answered

  port.Close();  // the readers go: the peer's writers see them leave
  EXPECT_TRUE(neurodmc::testing::WaitUntil(
      [&] { return measurements.matched_readers() == 0 && commands.matched_readers() == 0; }, 10s));
}

}  // namespace
}  // namespace neurodmc::controller
