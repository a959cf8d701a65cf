// neurodmc-controller: DMC + neural network, learning online, over DDS, for one loop or many.
//
//   Reader<Measurement> ─┐                  ┌→ LoopInstance "a" (ControllerNode: Dmc + Mlp)
//   Reader<Disturbance> ─┼→ by loop_id ─────┼→ LoopInstance "b"
//   Reader<SetPoint>    ─┤                  └→ ...
//   Reader<OperatorCommand>┘  → Writer<ControlAction>, Writer<ControllerStatus>
//
// Triggered mode (default): each measurement is answered inside the reader's listener (the
// fastest path on Fast DDS), once its disturbance of the same sequence number is in.
// Clocked mode (--clocked): a clock thread steps every loop once per period on the newest
// measurement and disturbance, each within its age limit.
// A loop's lock is never held across a write. Checkpoints are copied on the control path and
// written by the main thread (their fsyncs would stall the control path).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "controller/app/loop_instance.h"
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

using neurodmc::controller::LoopInstance;
using neurodmc::controller::LoopOutcome;
using Clock = std::chrono::steady_clock;

struct Options {
  neurodmc::process::CommonOptions common;
  std::vector<std::string> loops;  // ID or ID=SCENARIO
  std::string weights;
  std::string checkpoint;
  int checkpoint_every = 100;
  std::string kind = "neural";
  bool no_learning = false;
  std::uint64_t samples = 0;
  double idle_exit = 0.0;
  bool clocked = false;
  double period = 0.0;
  double time_scale = 1.0;
  double max_age = 0.0;
  double max_measurement_age = 0.0;
  double max_disturbance_age = 0.0;
  neurodmc::process::TransportOptions transport;
};

// "{loop}" in a path becomes the loop id, so that many loops keep their own weight files.
std::string ForLoop(std::string path, const std::string& loop_id) {
  const std::string placeholder = "{loop}";
  for (auto at = path.find(placeholder); at != std::string::npos; at = path.find(placeholder)) {
    path.replace(at, placeholder.size(), loop_id);
  }
  return path;
}

double Seconds(Clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

// One loop, built from its scenario: everything that can be wrong fails here, before DDS.
std::unique_ptr<LoopInstance> MakeLoop(const Options& options, const std::string& loop_id,
                                       const std::string& scenario_path, double* period_s) {
  const neurodmc::config::Scenario scenario = neurodmc::config::LoadScenario(scenario_path);
  const auto model = neurodmc::config::BuildModel(scenario);
  const auto kind = options.kind == "dmc"     ? neurodmc::config::ControllerKind::kDmc
                    : options.kind == "ffdmc" ? neurodmc::config::ControllerKind::kFeedforwardDmc
                                              : neurodmc::config::ControllerKind::kNeuralDmc;
  neurodmc::controller::NeuralDmc controller = neurodmc::config::BuildController(scenario, model, kind);
  const std::string weights = ForLoop(options.weights, loop_id);
  if (!weights.empty() && controller.has_learner()) {
    neurodmc::learner::Mlp loaded = neurodmc::learner::LoadWeights(weights);
    const auto& expected = controller.learner().network();
    if (loaded.layer_sizes() != expected.layer_sizes() || loaded.has_bias() != expected.has_bias()) {
      throw neurodmc::config::ConfigError(weights, "layer_sizes",
                                          "the weights do not fit the scenario's network");
    }
    controller.mutable_learner().mutable_network() = std::move(loaded);
    spdlog::info("loop '{}': weights loaded from {}", loop_id, weights);
  }
  std::optional<neurodmc::controller::ClockedInputs> clocked;
  if (options.clocked) {
    // The DMC's model is sampled at the plant file's sample time: that is the control period.
    const double period = options.period > 0.0
                              ? options.period
                              : scenario.plant.sample_time *
                                    neurodmc::process::SecondsPerTimeUnit(scenario.plant.time_unit) /
                                    options.time_scale;
    if (*period_s > 0.0 && std::abs(period - *period_s) > 1e-9 * period) {
      throw neurodmc::config::ConfigError(scenario_path, "plant.sample_time",
                                          "clocked loops of one process share one period");
    }
    *period_s = period;
    const double both = options.max_age > 0.0 ? options.max_age : 2.0 * period;
    clocked.emplace(scenario.plant.num_outputs(), scenario.plant.num_disturbances(),
                    options.max_measurement_age > 0.0 ? options.max_measurement_age : both,
                    options.max_disturbance_age > 0.0 ? options.max_disturbance_age : both);
  }
  neurodmc::controller::LoopSettings settings{loop_id, ForLoop(options.checkpoint, loop_id),
                                              options.checkpoint_every, scenario.learner.seed,
                                              scenario.learner.initial_weight_scale};
  neurodmc::controller::ControllerNode node(std::move(controller), !options.no_learning,
                                            scenario.operating_point);
  const auto& point = node.operating_point();
  spdlog::info("loop '{}': {} mode, operating point CVs {}, MVs {}, disturbances {}", loop_id,
               options.clocked ? "clocked" : "triggered",
               point.capture_outputs ? "captured at start" : fmt::format("{}", fmt::join(point.outputs, ", ")),
               fmt::format("{}", fmt::join(point.inputs, ", ")),
               point.capture_disturbances ? "captured at start"
                                          : fmt::format("{}", fmt::join(point.disturbances, ", ")));
  return std::make_unique<LoopInstance>(std::move(settings), std::move(node), std::move(clocked));
}

class ControllerProcess {
 public:
  ControllerProcess(const Options& options, std::vector<std::unique_ptr<LoopInstance>> loops,
                    double period_s)
      : options_(options),
        loops_(std::move(loops)),
        period_s_(period_s),
        participant_(options.common.domain,
                     neurodmc::process::ToParticipantOptions(options.transport, "neurodmc-controller")),
        control_writer_(participant_),
        status_writer_(participant_) {
    std::sort(loops_.begin(), loops_.end(),
              [](const auto& a, const auto& b) { return a->loop_id() < b->loop_id(); });
    using neurodmc::dds::ReaderOptions;
    ReaderOptions<neurodmc::Measurement> on_measurement;
    on_measurement.on_sample = [this](const neurodmc::Measurement& m, const auto&) {
      LoopInstance* loop = Find(m.loop_id());
      if (loop == nullptr) return;
      Handle(*loop, [&](auto* control, auto* status) {
        return loop->OnMeasurement(m.sequence_number(), m.sample_time(),
                                   neurodmc::dds::FromWire(m.values()), Seconds(Clock::now()),
                                   control, status);
      });
    };
    ReaderOptions<neurodmc::Disturbance> on_disturbance;
    on_disturbance.on_sample = [this](const neurodmc::Disturbance& d, const auto&) {
      LoopInstance* loop = Find(d.loop_id());
      if (loop == nullptr) return;
      Handle(*loop, [&](auto* control, auto* status) {
        return loop->OnDisturbance(d.sequence_number(), neurodmc::dds::FromWire(d.values()),
                                   Seconds(Clock::now()), control, status);
      });
    };
    ReaderOptions<neurodmc::SetPoint> on_setpoint;
    on_setpoint.on_sample = [this](const neurodmc::SetPoint& s, const auto&) {
      LoopInstance* loop = Find(s.loop_id());
      if (loop != nullptr && !loop->OnSetPoint(neurodmc::dds::FromWire(s.values()))) {
        spdlog::warn("loop '{}': set point rejected ({} values, or not all finite)", loop->loop_id(),
                     s.values().size());
      }
    };
    ReaderOptions<neurodmc::OperatorCommand> on_command;
    on_command.on_sample = [this](const neurodmc::OperatorCommand& c, const auto&) {
      if (LoopInstance* loop = Find(c.loop_id())) loop->OnCommand(c);
    };
    measurement_reader_.emplace(participant_, std::move(on_measurement));
    disturbance_reader_.emplace(participant_, std::move(on_disturbance));
    setpoint_reader_.emplace(participant_, std::move(on_setpoint));
    command_reader_.emplace(participant_, std::move(on_command));
  }

  int Run() {
    spdlog::info("{} loop(s) on domain {}{}: waiting for measurements", loops_.size(),
                 options_.common.domain,
                 period_s_ > 0.0 ? fmt::format(", clocked every {:.6g} s", period_s_) : "");
    std::thread clock;
    if (period_s_ > 0.0) clock = std::thread([this] { RunClock(); });
    while (!neurodmc::process::ShutdownSignal::requested() && !Done()) {
      bool saved = false;
      for (auto& loop : loops_) saved |= loop->SavePendingCheckpoint(std::chrono::milliseconds(0));
      if (!saved) neurodmc::process::ShutdownSignal::WaitFor(std::chrono::milliseconds(20));
    }
    stopping_.store(true);
    if (clock.joinable()) clock.join();
    // Stop the readers first, so that no callback runs while we checkpoint and exit.
    measurement_reader_.reset();
    disturbance_reader_.reset();
    setpoint_reader_.reset();
    command_reader_.reset();
    if (!status_writer_.WaitForAcknowledgments(std::chrono::seconds(5)) ||
        !control_writer_.WaitForAcknowledgments(std::chrono::seconds(5))) {
      spdlog::warn("not every sample was acknowledged before exit");
    }
    for (auto& loop : loops_) loop->SaveAtExit();
    return neurodmc::process::kExitOk;
  }

 private:
  // The loop a sample is for; nullptr for another loop's (a binary search, no allocation).
  LoopInstance* Find(const eprosima::fastrtps::fixed_string<64>& id) {
    const std::string_view wanted(id.c_str(), id.size());
    const auto at = std::lower_bound(loops_.begin(), loops_.end(), wanted,
                                     [](const auto& loop, std::string_view key) {
                                       return std::string_view(loop->loop_id()) < key;
                                     });
    return at != loops_.end() && (*at)->loop_id() == wanted ? at->get() : nullptr;
  }

  bool Done() const {
    if (options_.samples > 0 &&
        std::all_of(loops_.begin(), loops_.end(),
                    [&](const auto& loop) { return loop->handled() >= options_.samples; })) {
      return true;
    }
    if (options_.idle_exit > 0.0 && any_sample_.load() &&
        Clock::now() - last_sample_.load() > std::chrono::duration<double>(options_.idle_exit)) {
      spdlog::info("no measurement for {} s: stopping", options_.idle_exit);
      return true;
    }
    return false;
  }

  // Clocked mode: every loop once per period, on an absolute schedule (no drift). A period
  // missed altogether (the machine stalled) is skipped, not run late in a burst.
  void RunClock() {
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s_));
    Clock::time_point next = Clock::now() + period;
    while (!stopping_.load() && !neurodmc::process::ShutdownSignal::requested()) {
      std::this_thread::sleep_until(next);
      const double now = Seconds(Clock::now());
      for (auto& loop : loops_) {
        Handle(*loop, [&](auto* control, auto* status) { return loop->Tick(now, control, status); });
      }
      next += period;
      while (next < Clock::now()) next += period;
    }
  }

  template <class Decide>
  void Handle(LoopInstance& loop, Decide&& decide) {
    // One message of each kind per thread, reused: after the first sample nothing allocates.
    thread_local neurodmc::ControlAction control;
    thread_local neurodmc::ControllerStatus status;
    const LoopOutcome outcome = decide(&control, &status);
    if (!outcome.publish_status && !outcome.publish_control) return;
    // Discovery is not symmetric: the plant may see our writer before our writer sees its
    // reader, and a control written then is lost. Only the first control waits (a plant that
    // has gone must not stall the clock or the exit).
    if (outcome.publish_control && !control_reader_seen_.load() &&
        control_writer_.matched_readers() == 0 &&
        !control_writer_.WaitForMatch(std::chrono::seconds(5))) {
      spdlog::warn("no reader for the control of sample {}", control.sequence_number());
    }
    if (outcome.publish_control) control_reader_seen_.store(true);
    if (outcome.publish_control && !control_writer_.Write(control)) spdlog::error("control write failed");
    if (outcome.publish_status && !status_writer_.Write(status)) spdlog::error("status write failed");
    last_sample_.store(Clock::now());
    any_sample_.store(true);
    if (outcome.checkpoint_due) loop.QueueCheckpoint();
  }

  const Options& options_;
  std::vector<std::unique_ptr<LoopInstance>> loops_;  // sorted by loop id
  const double period_s_;                             // 0: triggered
  std::atomic<bool> stopping_{false};
  std::atomic<bool> any_sample_{false};
  std::atomic<bool> control_reader_seen_{false};
  std::atomic<Clock::time_point> last_sample_{Clock::now()};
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
               "feedforward of the measured disturbances online (Lee & Park, 1992). It serves one "
               "loop (--loop-id) or several (--loop), one DMC + network each, and answers every "
               "Measurement of a loop (or, --clocked, every period) with a ControlAction and a "
               "ControllerStatus."};
  Options options;
  neurodmc::process::AddCommonOptions(app, &options.common, false);
  app.add_option("--loop", options.loops,
                 "serve this loop, ID or ID=SCENARIO (default scenario: --config); repeat for "
                 "several loops (replaces --loop-id)");
  app.add_option("--weights", options.weights,
                 "load the network's weights from this file at start ({loop}: the loop id)");
  app.add_option("--checkpoint", options.checkpoint,
                 "save the weights here periodically and at exit (atomic; default: --weights; "
                 "{loop}: the loop id)");
  app.add_option("--checkpoint-every", options.checkpoint_every,
                 "samples between checkpoints (0: only at exit)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--kind", options.kind, "neural (DMC + network), dmc, or ffdmc (feedforward DMC)")
      ->check(CLI::IsMember({"neural", "dmc", "ffdmc"}))
      ->capture_default_str();
  app.add_flag("--no-learning", options.no_learning, "start with learning off");
  app.add_option("--samples", options.samples,
                 "stop once every loop has handled this many samples (0: run until a signal)");
  app.add_option("--idle-exit", options.idle_exit,
                 "stop when no measurement has come for this many seconds (0: never)");
  app.add_flag("--clocked", options.clocked,
               "step on the controller's own period with the newest measurement and disturbance "
               "(for plants that publish at their own rate, or from several processes)");
  app.add_option("--period", options.period,
                 "clocked: the period in wall-clock seconds (default: the plant's sample time / "
                 "--time-scale)")
      ->check(CLI::PositiveNumber);
  app.add_option("--time-scale", options.time_scale,
                 "clocked: plant seconds per wall-clock second (a simulated plant run faster)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-age", options.max_age,
                 "clocked: the oldest measurement and disturbance a tick may use, in seconds "
                 "(default: two periods); a tick with an older one holds the MVs")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-measurement-age", options.max_measurement_age,
                 "clocked: the age limit of the measurement alone (overrides --max-age)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-disturbance-age", options.max_disturbance_age,
                 "clocked: the age limit of the disturbance alone (overrides --max-age)")
      ->check(CLI::PositiveNumber);
  neurodmc::process::AddTransportOptions(app, &options.transport);
  CLI11_PARSE(app, argc, argv);
  if (options.checkpoint.empty()) options.checkpoint = options.weights;

  return neurodmc::process::RunProcess("neurodmc-controller", [&] {
    neurodmc::process::SetUpLogging("controller", options.common.log_level);
    neurodmc::process::ShutdownSignal::Install();
    std::vector<std::pair<std::string, std::string>> specs;  // loop id, scenario
    for (const std::string& loop : options.loops) {
      const auto equals = loop.find('=');
      specs.emplace_back(loop.substr(0, equals),
                         equals == std::string::npos ? options.common.config : loop.substr(equals + 1));
    }
    if (specs.empty()) specs.emplace_back(options.common.loop_id, options.common.config);
    for (const auto& [id, scenario] : specs) {
      if (id.empty() || id.size() > 64) {
        throw neurodmc::config::ConfigError("--loop", id, "a loop id has 1 to 64 characters");
      }
      if (scenario.empty()) {
        throw neurodmc::config::ConfigError("--config", id, "loop '" + id + "' has no scenario");
      }
      if (std::count_if(specs.begin(), specs.end(), [&](const auto& s) { return s.first == id; }) > 1) {
        throw neurodmc::config::ConfigError("--loop", id, "loop '" + id + "' is given twice");
      }
    }
    for (const std::string* path : {&options.weights, &options.checkpoint}) {
      if (specs.size() > 1 && !path->empty() && path->find("{loop}") == std::string::npos) {
        throw neurodmc::config::ConfigError(*path, "",
                                            "several loops need '{loop}' in the weight file name");
      }
    }
    std::vector<std::unique_ptr<LoopInstance>> loops;
    double period_s = 0.0;
    for (const auto& [id, scenario] : specs) loops.push_back(MakeLoop(options, id, scenario, &period_s));
    ControllerProcess process(options, std::move(loops), period_s);
    return process.Run();
  });
}
