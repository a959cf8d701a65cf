// neurodmc-controller: DMC + neural network, learning online, over DDS, for one loop or many.
//
//   Reader<Measurement> ───┐   DdsControllerPort   ControllerApplication  ┌→ LoopInstance "a"
//   Reader<Disturbance> ───┼→ (listeners) ───────→ by loop_id ───────────┼→ LoopInstance "b"
//   Reader<SetPoint> ──────┤                       (binary search)        └→ ...
//   Reader<OperatorCommand>┘                                                  ControllerNode:
//                                                                             Dmc + Mlp
//   Writer<ControlAction>    ←─ FillControlAction    ←─ LoopReport ←─────────┘
//   Writer<ControllerStatus> ←─ FillControllerStatus ←─┘
//
// Triggered mode (default): each measurement is answered inside the reader's listener (the
// fastest path on Fast DDS), once its disturbance of the same sequence number is in.
// Clocked mode (--clocked): the listeners only fill each loop's one-slot mailbox; a clock
// thread steps every loop once per period on the newest measurement and disturbance, each
// within its age limit. Periodic checkpoints (weights + the node's memory) are asked for on
// the control path and copied and written by the main thread, which sleeps on one event (a
// checkpoint asked for, --samples reached, a signal); --checkpoint-every 1 writes each one
// on the control path before its answer goes out (an exact restart after kill -9).
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "controller/app/controller_application.h"
#include "controller/app/dds_controller_port.h"
#include "controller/app/loop_builder.h"
#include "controller/app/loop_spec.h"
#include "idl/participant.h"
#include "tools/process/process_support.h"
#include "tools/process/real_time.h"
#include "tools/process/transport_options.h"

namespace {

// A process listens for another controller of its loops for a second before it drives them.
neurodmc::controller::ApplicationSettings ListenFirst() {
  neurodmc::controller::ApplicationSettings settings;
  settings.listen_s = 1.0;
  return settings;
}

struct Options {
  neurodmc::process::CommonOptions common;
  std::vector<std::string> loops;  // ID or ID=SCENARIO
  neurodmc::controller::LoopOptions loop;
  neurodmc::controller::ApplicationSettings application = ListenFirst();
  neurodmc::process::TransportOptions transport;
  neurodmc::process::RealTimeOptions real_time;
};

void AddOptions(CLI::App& app, Options* options) {
  neurodmc::controller::LoopOptions& loop = options->loop;
  neurodmc::process::AddCommonOptions(app, &options->common, false);
  neurodmc::process::AddRealTimeOptions(app, &options->real_time);
  app.add_option("--loop", options->loops,
                 "serve this loop, ID or ID=SCENARIO (default scenario: --config); repeat for "
                 "several loops (replaces --loop-id)");
  app.add_option("--weights", loop.weights,
                 "start from the network's weights in this file (a weight file or a "
                 "checkpoint; it must exist; the DMC starts fresh; {loop}: the loop id)");
  app.add_option("--checkpoint", loop.checkpoint,
                 "the checkpoint file (the weights and the controller's memory): without "
                 "--weights it resumes from it if it exists (else starts fresh), and it is "
                 "saved there at start, periodically and at exit (atomic; default: --weights; "
                 "{loop}: the loop id)");
  app.add_option("--checkpoint-every", loop.checkpoint_every,
                 "samples between checkpoints (0: only at exit; 1: every sample, before its "
                 "answer is sent, for an exact restart after a crash)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--kind", loop.kind, "neural (DMC + network), dmc, or ffdmc (feedforward DMC)")
      ->check(CLI::IsMember({"neural", "dmc", "ffdmc"}))
      ->capture_default_str();
  app.add_flag("--no-learning", loop.no_learning, "start with learning off");
  app.add_flag("--standby", loop.standby,
               "a hot standby: step every sample beside the controller that drives the loop, "
               "publishing nothing, and take over (bumplessly) when its answer to a sample has "
               "not come within --takeover-timeout (without it, a second controller on a loop "
               "stops driving it and exits with code 4); triggered mode only");
  app.add_option("--takeover-timeout", loop.takeover_timeout,
                 "standby: seconds to wait for the primary's answer to a sample before taking "
                 "over (default: half the plant's sample time / --time-scale)")
      ->check(CLI::PositiveNumber);
  app.add_option("--listen", options->application.listen_s,
                 "seconds to listen for another controller of the loop before driving it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--samples", options->application.samples,
                 "stop once every loop has handled this many samples (0: run until a signal)");
  app.add_option("--idle-exit", options->application.idle_exit_s,
                 "stop when no measurement has come for this many seconds (0: never)");
  app.add_flag("--clocked", loop.clocked,
               "step on the controller's own period with the newest measurement and disturbance "
               "(for plants that publish at their own rate, or from several processes)")
      ->excludes("--standby");
  app.add_option("--period", loop.period,
                 "clocked: the period in wall-clock seconds (default: the plant's sample time / "
                 "--time-scale)")
      ->check(CLI::PositiveNumber);
  app.add_option(
         "--time-scale", loop.time_scale,
         "clocked and --standby: plant seconds per wall-clock second (a simulated plant run "
         "faster)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-age", loop.max_age,
                 "clocked: the oldest measurement and disturbance a tick may use, in seconds "
                 "(default: two periods); a tick with an older one holds the MVs")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-measurement-age", loop.max_measurement_age,
                 "clocked: the age limit of the measurement alone (overrides --max-age)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-disturbance-age", loop.max_disturbance_age,
                 "clocked: the age limit of the disturbance alone (overrides --max-age)")
      ->check(CLI::PositiveNumber);
  neurodmc::process::AddTransportOptions(app, &options->transport);
}

// While it lives, SIGINT and SIGTERM stop the application (on every exit path it lets go).
class StopOnSignal {
 public:
  explicit StopOnSignal(neurodmc::controller::ControllerApplication& application) {
    neurodmc::process::ShutdownSignal::OnRequest([&application] { application.Stop(); });
  }
  ~StopOnSignal() { neurodmc::process::ShutdownSignal::OnRequest({}); }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
};

int Serve(Options& options) {
  using neurodmc::process::ShutdownSignal;
  neurodmc::process::SetUpLogging("controller", options.common.log_level);
  ShutdownSignal::Install();
  // Every loop is built, and so every configuration error found, before any DDS entity.
  const auto specs = neurodmc::controller::ParseLoopSpecs(
      options.loops, options.common.loop_id, options.common.config,
      {options.loop.weights, options.loop.checkpoint});
  neurodmc::controller::LoopBuilder builder(options.loop);
  std::vector<std::unique_ptr<neurodmc::controller::LoopInstance>> loops;
  loops.reserve(specs.size());
  for (const auto& spec : specs) loops.push_back(builder.Build(spec));
  options.application.period_s = builder.period_s();
  options.application.where = "on domain " + std::to_string(options.common.domain);

  // Before the participant: its threads (the control path) inherit the scheduling.
  neurodmc::process::EnterRealTime(options.real_time, "controller");
  // Enabled by the port once every reader exists (ToParticipantOptions: enable_later).
  neurodmc::dds::Participant participant(
      options.common.domain,
      neurodmc::process::ToParticipantOptions(options.transport, "neurodmc-controller"));
  neurodmc::controller::DdsControllerPort port(participant);
  neurodmc::controller::ControllerApplication application(options.application, std::move(loops),
                                                          port);
  const StopOnSignal stop_on_signal(application);
  application.Run();
  return application.refused() ? neurodmc::process::kExitRefused : neurodmc::process::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "neurodmc-controller: DMC with a neural network in parallel that learns the "
      "feedforward of the measured disturbances online (Lee & Park, 1992). It serves one "
      "loop (--loop-id) or several (--loop), one DMC + network each, and answers every "
      "Measurement of a loop (or, --clocked, every period) with a ControlAction and a "
      "ControllerStatus."};
  Options options;
  AddOptions(app, &options);
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  if (options.loop.checkpoint.empty()) options.loop.checkpoint = options.loop.weights;
  return neurodmc::process::RunProcess("neurodmc-controller", [&] { return Serve(options); });
}
