// neurodmc-controller: DMC + neural network, learning online, over DDS.
//
//   Reader<Measurement> ─┐
//   Reader<Disturbance> ─┼→ ControllerNode (pairs by sequence number, rejects bad samples)
//   Reader<SetPoint>    ─┘        → NeuralDmc (Dmc + Mlp, Eqs. 9-13)
//                                 → ControlAdapter → Writer<ControlAction>, Writer<ControllerStatus>
//   Reader<OperatorCommand> → learning on/off, reset/save weights, auto/manual
//
// Each sample is handled inside the reader's listener (the fastest path on Fast DDS); the
// node's mutex is never held across a write. A periodic checkpoint only copies the weights
// there; the main thread writes the file (its fsyncs would stall the control path).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "controller/app/control_adapter.h"
#include "controller/app/controller_node.h"
#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"
#include "idl/wire_vector.h"
#include "learner/weight_file.h"
#include "tools/config/config_node.h"
#include "tools/config/scenario.h"
#include "tools/process/process_support.h"
#include "tools/process/transport_options.h"

namespace {

using neurodmc::controller::ControllerNode;
using neurodmc::controller::NodeOutput;
using neurodmc::controller::Rejection;
using Clock = std::chrono::steady_clock;

struct Options {
  neurodmc::process::CommonOptions common;
  std::string weights;
  std::string checkpoint;
  int checkpoint_every = 100;
  std::string kind = "neural";
  bool no_learning = false;
  std::uint64_t samples = 0;
  double idle_exit = 0.0;
  neurodmc::process::TransportOptions transport;
};

class ControllerProcess {
 public:
  ControllerProcess(const Options& options, ControllerNode node, const neurodmc::config::Scenario& scenario)
      : options_(options),
        scenario_(scenario),
        node_(std::move(node)),
        participant_(options.common.domain,
                     neurodmc::process::ToParticipantOptions(options.transport, "neurodmc-controller")),
        control_writer_(participant_),
        status_writer_(participant_) {
    using neurodmc::dds::ReaderOptions;
    ReaderOptions<neurodmc::Measurement> on_measurement;
    on_measurement.on_sample = [this](const neurodmc::Measurement& m, const auto&) {
      if (m.loop_id() != options_.common.loop_id) return;
      Handle([&] {
        return node_.OnMeasurement(m.sequence_number(), m.sample_time(),
                                   neurodmc::dds::FromWire(m.values()));
      });
    };
    ReaderOptions<neurodmc::Disturbance> on_disturbance;
    on_disturbance.on_sample = [this](const neurodmc::Disturbance& d, const auto&) {
      if (d.loop_id() != options_.common.loop_id) return;
      Handle([&] {
        return node_.OnDisturbance(d.sequence_number(), neurodmc::dds::FromWire(d.values()));
      });
    };
    ReaderOptions<neurodmc::SetPoint> on_setpoint;
    on_setpoint.on_sample = [this](const neurodmc::SetPoint& s, const auto&) {
      if (s.loop_id() != options_.common.loop_id) return;
      std::lock_guard<std::mutex> lock(mutex_);
      if (!node_.OnSetPoint(neurodmc::dds::FromWire(s.values()))) {
        spdlog::warn("set point rejected: {} values, need {} finite ones", s.values().size(),
                     node_.controller().dmc().num_outputs());
      }
    };
    ReaderOptions<neurodmc::OperatorCommand> on_command;
    on_command.on_sample = [this](const neurodmc::OperatorCommand& c, const auto&) {
      if (c.loop_id() != options_.common.loop_id) return;
      OnCommand(c);
    };
    // The periodic checkpoints' copies of the network, made now so that the listener's
    // copy allocates nothing (same shapes).
    if (!options_.checkpoint.empty() && options_.checkpoint_every > 0 &&
        node_.controller().has_learner()) {
      snapshots_.assign(kQueuedCheckpoints, node_.controller().learner().network());
      snapshot_samples_.assign(kQueuedCheckpoints, 0);
      saving_.emplace(node_.controller().learner().network());
    }
    measurement_reader_.emplace(participant_, std::move(on_measurement));
    disturbance_reader_.emplace(participant_, std::move(on_disturbance));
    setpoint_reader_.emplace(participant_, std::move(on_setpoint));
    command_reader_.emplace(participant_, std::move(on_command));
  }

  int Run() {
    spdlog::info("loop '{}' on domain {}: waiting for measurements", options_.common.loop_id,
                 options_.common.domain);
    while (!neurodmc::process::ShutdownSignal::requested()) {
      SavePendingCheckpoint(std::chrono::milliseconds(50));
      if (neurodmc::process::ShutdownSignal::requested()) break;
      if (options_.samples > 0 && handled_.load() >= options_.samples) break;
      if (fatal_.load()) break;
      if (options_.idle_exit > 0.0 && handled_.load() > 0 &&
          Clock::now() - last_sample_.load() > std::chrono::duration<double>(options_.idle_exit)) {
        spdlog::info("no measurement for {} s: stopping", options_.idle_exit);
        break;
      }
    }
    {  // A callback waiting for room in the checkpoint queue must not hold up the readers.
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    checkpoint_room_.notify_all();
    // Stop the readers first, so that no callback runs while we checkpoint and exit.
    measurement_reader_.reset();
    disturbance_reader_.reset();
    setpoint_reader_.reset();
    command_reader_.reset();
    if (!status_writer_.WaitForAcknowledgments(std::chrono::seconds(1)) ||
        !control_writer_.WaitForAcknowledgments(std::chrono::seconds(1))) {
      spdlog::warn("not every sample was acknowledged before exit");
    }
    // The queued periodic ones first: the exit one is newer.
    while (SavePendingCheckpoint(std::chrono::milliseconds(0))) {
    }
    Checkpoint("exit");
    const auto& counters = node_.counters();
    spdlog::info("stopped after {} samples ({} rejected)", counters.samples, counters.rejected);
    return fatal_.load() ? neurodmc::process::kExitFailure : neurodmc::process::kExitOk;
  }

 private:
  template <class Decide>
  void Handle(Decide&& decide) {
    // One message of each kind per thread, reused: after the first sample nothing allocates.
    thread_local neurodmc::ControlAction control;
    thread_local neurodmc::ControllerStatus status;
    bool publish_control = false;
    bool checkpoint = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const Clock::time_point start = Clock::now();
      const std::optional<NodeOutput> out = decide();
      if (!out) return;
      const double compute_us =
          std::chrono::duration<double, std::micro>(Clock::now() - start).count();
      if (out->rejection != Rejection::kNone) {
        spdlog::warn("measurement {} rejected: {}{}", out->sequence_number,
                     neurodmc::controller::ToString(out->rejection),
                     out->publish_control ? " (MVs held)" : "");
      }
      publish_control = out->publish_control;
      if (publish_control) neurodmc::controller::FillControlAction(*out, options_.common.loop_id, &control);
      neurodmc::controller::FillControllerStatus(*out, node_, options_.common.loop_id, compute_us,
                                                 0, &status);
      if (out->stepped) {
        ++since_checkpoint_;
        checkpoint = options_.checkpoint_every > 0 && since_checkpoint_ >= options_.checkpoint_every;
      }
    }
    // Discovery is not symmetric: the plant may see our writer before our writer sees its
    // reader, and a control written then is lost. Only the first samples can wait here.
    if (publish_control && control_writer_.matched_readers() == 0 &&
        !control_writer_.WaitForMatch(std::chrono::seconds(5))) {
      spdlog::warn("no reader for the control of sample {}", control.sequence_number());
    }
    if (publish_control && !control_writer_.Write(control)) spdlog::error("control write failed");
    if (!status_writer_.Write(status)) spdlog::error("status write failed");
    last_sample_.store(Clock::now());
    handled_.fetch_add(1);
    if (checkpoint) {
      std::unique_lock<std::mutex> lock(mutex_);
      if (TakeSnapshot(lock)) {
        lock.unlock();
        checkpoint_due_.notify_one();  // the main thread writes the file
      }
    }
  }

  // On the control path, with @p lock held: queues a copy of the weights for the main thread
  // to write (no allocation, no I/O). Should the file writes be that far behind that the
  // queue is full, it waits for room, as the synchronous write it replaces did: no
  // checkpoint is ever skipped. Returns whether one was queued.
  bool TakeSnapshot(std::unique_lock<std::mutex>& lock) {
    since_checkpoint_ = 0;
    if (snapshots_.empty()) return false;
    checkpoint_room_.wait(lock, [&] { return queued_snapshots_ < snapshots_.size() || stopping_; });
    if (queued_snapshots_ == snapshots_.size()) return false;  // stopping: the exit one follows
    const std::size_t slot = (first_snapshot_ + queued_snapshots_) % snapshots_.size();
    snapshots_[slot] = node_.controller().learner().network();
    snapshot_samples_[slot] = node_.counters().samples;
    ++queued_snapshots_;
    return true;
  }

  // On the main thread: waits up to @p timeout for a snapshot, and writes the oldest one
  // (without the mutex, so the control path goes on meanwhile). Returns whether one was due.
  bool SavePendingCheckpoint(std::chrono::milliseconds timeout) {
    std::uint64_t samples = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!checkpoint_due_.wait_for(lock, timeout, [&] { return queued_snapshots_ > 0; })) {
        return false;
      }
      std::swap(snapshots_[first_snapshot_], *saving_);  // moves: no copy, no allocation
      samples = snapshot_samples_[first_snapshot_];
      first_snapshot_ = (first_snapshot_ + 1) % snapshots_.size();
      --queued_snapshots_;
    }
    checkpoint_room_.notify_one();
    try {
      neurodmc::learner::SaveWeights(*saving_, options_.checkpoint);
      spdlog::info("weights saved to {} at sample {} (periodic)", options_.checkpoint, samples);
    } catch (const std::exception& e) {
      spdlog::error("cannot save weights: {}", e.what());
    }
    return true;
  }

  void OnCommand(const neurodmc::OperatorCommand& command) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (last_command_ && *last_command_ == command.id()) return;  // a repeat of the same command
    last_command_ = command.id();
    switch (command.command()) {
      case neurodmc::LEARNING_ON: node_.set_learning(true); spdlog::info("learning on"); break;
      case neurodmc::LEARNING_OFF: node_.set_learning(false); spdlog::info("learning off"); break;
      case neurodmc::AUTO: node_.set_auto(true); spdlog::info("auto"); break;
      case neurodmc::MANUAL: node_.set_auto(false); spdlog::info("manual: MVs held"); break;
      case neurodmc::RESET_WEIGHTS: {
        const auto& learner = scenario_.learner;
        node_.mutable_controller().mutable_learner().mutable_network().InitializeRandom(
            learner.seed, learner.initial_weight_scale);
        spdlog::info("weights reset (seed {})", learner.seed);
        break;
      }
      case neurodmc::SAVE_WEIGHTS: {
        const std::string argument = command.argument().to_string();
        const std::string path = argument.empty() ? options_.checkpoint : argument;
        Save(path, "on request");
        break;
      }
    }
  }

  // Called with mutex_ held.
  void Checkpoint(const char* why) {
    since_checkpoint_ = 0;
    if (!options_.checkpoint.empty()) Save(options_.checkpoint, why);
  }

  void Save(const std::string& path, const char* why) {
    if (path.empty() || !node_.controller().has_learner()) return;
    try {
      neurodmc::learner::SaveWeights(node_.controller().learner().network(), path);
      spdlog::info("weights saved to {} at sample {} ({})", path, node_.counters().samples, why);
    } catch (const std::exception& e) {
      spdlog::error("cannot save weights: {}", e.what());
    }
  }

  const Options& options_;
  const neurodmc::config::Scenario& scenario_;
  std::mutex mutex_;
  ControllerNode node_;
  std::optional<std::uint64_t> last_command_;
  int since_checkpoint_ = 0;
  // Periodic checkpoints (see TakeSnapshot): a ring of snapshots not yet written, guarded by
  // mutex_ with its indices and stopping_; saving_ belongs to the main thread.
  static constexpr std::size_t kQueuedCheckpoints = 2;
  std::vector<neurodmc::learner::Mlp> snapshots_;
  std::vector<std::uint64_t> snapshot_samples_;
  std::size_t first_snapshot_ = 0;
  std::size_t queued_snapshots_ = 0;
  bool stopping_ = false;
  std::optional<neurodmc::learner::Mlp> saving_;
  std::condition_variable checkpoint_due_;   // a snapshot was queued
  std::condition_variable checkpoint_room_;  // a snapshot was taken off the queue
  std::atomic<std::uint64_t> handled_{0};
  std::atomic<Clock::time_point> last_sample_{Clock::now()};
  std::atomic<bool> fatal_{false};
  neurodmc::dds::Participant participant_;
  neurodmc::dds::TypedWriter<neurodmc::ControlAction> control_writer_;
  neurodmc::dds::TypedWriter<neurodmc::ControllerStatus> status_writer_;
  std::optional<neurodmc::dds::TypedReader<neurodmc::Measurement>> measurement_reader_;
  std::optional<neurodmc::dds::TypedReader<neurodmc::Disturbance>> disturbance_reader_;
  std::optional<neurodmc::dds::TypedReader<neurodmc::SetPoint>> setpoint_reader_;
  std::optional<neurodmc::dds::TypedReader<neurodmc::OperatorCommand>> command_reader_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"neurodmc-controller: DMC with a neural network in parallel that learns the "
               "feedforward of the measured disturbances online (Lee & Park, 1992). It answers "
               "every Measurement of its loop with a ControlAction and a ControllerStatus."};
  Options options;
  neurodmc::process::AddCommonOptions(app, &options.common);
  app.add_option("--weights", options.weights, "load the network's weights from this file at start")
      ->check(CLI::ExistingFile);
  app.add_option("--checkpoint", options.checkpoint,
                 "save the weights here periodically and at exit (atomic; default: --weights)");
  app.add_option("--checkpoint-every", options.checkpoint_every,
                 "samples between checkpoints (0: only at exit)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--kind", options.kind, "neural (DMC + network), dmc, or ffdmc (feedforward DMC)")
      ->check(CLI::IsMember({"neural", "dmc", "ffdmc"}))
      ->capture_default_str();
  app.add_flag("--no-learning", options.no_learning, "start with learning off");
  app.add_option("--samples", options.samples, "stop after this many samples (0: run until a signal)");
  app.add_option("--idle-exit", options.idle_exit,
                 "stop when no measurement has come for this many seconds (0: never)");
  neurodmc::process::AddTransportOptions(app, &options.transport);
  CLI11_PARSE(app, argc, argv);
  if (options.checkpoint.empty()) options.checkpoint = options.weights;

  return neurodmc::process::RunProcess("neurodmc-controller", [&] {
    neurodmc::process::SetUpLogging("controller", options.common.log_level);
    neurodmc::process::ShutdownSignal::Install();
    // Everything that can be wrong with the configuration fails here, before DDS.
    const neurodmc::config::Scenario scenario = neurodmc::config::LoadScenario(options.common.config);
    const auto model = neurodmc::config::BuildModel(scenario);
    const auto kind = options.kind == "dmc"     ? neurodmc::config::ControllerKind::kDmc
                      : options.kind == "ffdmc" ? neurodmc::config::ControllerKind::kFeedforwardDmc
                                                : neurodmc::config::ControllerKind::kNeuralDmc;
    neurodmc::controller::NeuralDmc controller = neurodmc::config::BuildController(scenario, model, kind);
    if (!options.weights.empty() && controller.has_learner()) {
      neurodmc::learner::Mlp loaded = neurodmc::learner::LoadWeights(options.weights);
      const auto& expected = controller.learner().network();
      if (loaded.layer_sizes() != expected.layer_sizes() || loaded.has_bias() != expected.has_bias()) {
        throw neurodmc::config::ConfigError(options.weights, "layer_sizes",
                                            "the weights do not fit the scenario's network");
      }
      controller.mutable_learner().mutable_network() = std::move(loaded);
      spdlog::info("weights loaded from {}", options.weights);
    }
    ControllerNode node(std::move(controller), !options.no_learning);
    ControllerProcess process(options, std::move(node), scenario);
    return process.Run();
  });
}
