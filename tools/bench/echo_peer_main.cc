// neurodmc-bench-echo: the bare Fast DDS peer that neurodmc-bench-loop compares the
// controller against. It is the controller process with the control computation taken out:
//
//   Reader<Measurement> ─┐
//   Reader<Disturbance> ─┴→ pair by sequence number → Writer<ControlAction> (same sizes)
//                                                  [→ Writer<ControllerStatus>, --status]
//
// Same idl layer, same participant profile, same topics and QoS profiles, and the reply is
// written inside the reader's listener, as the controller does. The answer carries u,
// u_dmc and u_network with as many values as the measurement has CVs (2 for Wood-Berry),
// so the bytes on the wire match the controller's.
#include <atomic>
#include <mutex>
#include <optional>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"
#include "tools/process/process_support.h"

namespace {

struct Options {
  neurodmc::process::CommonOptions common;
  bool status = false;
  std::string qos;
};

class EchoPeer {
 public:
  explicit EchoPeer(const Options& options)
      : options_(options),
        participant_(options.common.domain,
                     {options.qos, neurodmc::dds::kParticipantProfile, "neurodmc-bench-echo", ""}),
        control_writer_(participant_),
        status_writer_(participant_) {
    neurodmc::dds::ReaderOptions<neurodmc::Measurement> on_measurement;
    on_measurement.on_sample = [this](const neurodmc::Measurement& m, const auto&) {
      if (m.loop_id() != options_.common.loop_id) return;
      OnMeasurement(m);
    };
    neurodmc::dds::ReaderOptions<neurodmc::Disturbance> on_disturbance;
    on_disturbance.on_sample = [this](const neurodmc::Disturbance& d, const auto&) {
      if (d.loop_id() != options_.common.loop_id) return;
      OnDisturbance(d);
    };
    measurement_reader_.emplace(participant_, std::move(on_measurement));
    disturbance_reader_.emplace(participant_, std::move(on_disturbance));
  }

  int Run() {
    spdlog::info("echo for loop '{}' on domain {}{}", options_.common.loop_id,
                 options_.common.domain, options_.status ? " (with status)" : "");
    while (!neurodmc::process::ShutdownSignal::WaitFor(std::chrono::milliseconds(200))) {
    }
    measurement_reader_.reset();
    disturbance_reader_.reset();
    spdlog::info("stopped after {} replies", handled_.load());
    return neurodmc::process::kExitOk;
  }

 private:
  // The controller's pairing rule: a measurement waits for the disturbance of its number.
  void OnMeasurement(const neurodmc::Measurement& m) {
    Handle([&]() -> std::optional<Pair> {
      num_outputs_ = m.values().size();
      if (disturbance_sequence_ && *disturbance_sequence_ == m.sequence_number()) {
        pending_.reset();
        return Pair{m.sequence_number(), m.sample_time()};
      }
      pending_ = m.sequence_number();
      pending_sample_time_ = m.sample_time();
      return std::nullopt;
    });
  }

  void OnDisturbance(const neurodmc::Disturbance& d) {
    Handle([&]() -> std::optional<Pair> {
      disturbance_sequence_ = d.sequence_number();
      if (pending_ && *pending_ == d.sequence_number()) {
        pending_.reset();
        return Pair{d.sequence_number(), pending_sample_time_};
      }
      return std::nullopt;
    });
  }

  struct Pair {
    std::uint64_t sequence_number;
    double sample_time;
  };

  // As the controller's Handle: decide and fill under the mutex, write without it (an
  // in-process reader would run inside Write()). One message of each kind per thread,
  // reused, so nothing allocates after the first sample.
  template <class Decide>
  void Handle(Decide&& decide) {
    thread_local neurodmc::ControlAction control;
    thread_local neurodmc::ControllerStatus status;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const std::optional<Pair> pair = decide();
      if (!pair) return;
      const std::size_t n = num_outputs_;
      const double echo = static_cast<double>(pair->sequence_number);
      control.loop_id(options_.common.loop_id);
      control.sequence_number(pair->sequence_number);
      control.sample_time(pair->sample_time);
      control.u().assign(n, 0.0);
      control.u_dmc().assign(n, echo);
      control.u_network().assign(n, -echo);
      if (options_.status) {
        status.loop_id(options_.common.loop_id);
        status.sequence_number(pair->sequence_number);
        status.sample_time(pair->sample_time);
        status.delta_u_model().assign(n, 0.0);
        status.delta_u_disturbance().assign(n, 0.0);
        status.disturbance_estimate().assign(n, 0.0);
        status.setpoint().assign(n, 0.0);
        status.accepted(true);
        status.samples(++replies_);
      }
    }
    if (!control_writer_.Write(control)) spdlog::error("control write failed");
    if (options_.status && !status_writer_.Write(status)) spdlog::error("status write failed");
    handled_.fetch_add(1);
  }

  const Options& options_;
  std::mutex mutex_;
  std::optional<std::uint64_t> disturbance_sequence_;
  std::optional<std::uint64_t> pending_;
  double pending_sample_time_ = 0.0;
  std::size_t num_outputs_ = 0;
  std::uint64_t replies_ = 0;  // guarded by mutex_
  std::atomic<std::uint64_t> handled_{0};
  neurodmc::dds::Participant participant_;
  neurodmc::dds::TypedWriter<neurodmc::ControlAction> control_writer_;
  neurodmc::dds::TypedWriter<neurodmc::ControllerStatus> status_writer_;
  std::optional<neurodmc::dds::TypedReader<neurodmc::Measurement>> measurement_reader_;
  std::optional<neurodmc::dds::TypedReader<neurodmc::Disturbance>> disturbance_reader_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"neurodmc-bench-echo: the bare DDS peer of neurodmc-bench-loop. Answers each "
               "Measurement + Disturbance pair of a sequence number with a ControlAction of the "
               "same sizes, from inside the reader listener, and computes nothing."};
  Options options;
  neurodmc::process::AddCommonOptions(app, &options.common, /*config_required=*/false);
  app.add_flag("--status", options.status,
               "also publish a ControllerStatus per sample, as the controller does");
  app.add_option("--qos", options.qos, "QoS profile XML (default: the one shipped)");
  CLI11_PARSE(app, argc, argv);
  return neurodmc::process::RunProcess("neurodmc-bench-echo", [&] {
    neurodmc::process::SetUpLogging("bench-echo", options.common.log_level);
    neurodmc::process::ShutdownSignal::Install();
    EchoPeer peer(options);
    return peer.Run();
  });
}
