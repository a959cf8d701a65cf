// neurodmc-replay: a recorded loop played back onto the topics.
//
//   ReadRecording (a neurodmc-monitor sample log, or a CSV) → RecordingSource
//     → PlantRunner, per sample k: Writer<SetPoint> (where it changed), Writer<Disturbance>,
//       Writer<Measurement>                                        (ReplayPorts)
//   Reader<ControlAction>    → ReplayInbox → ControlComparison (recorded u against replayed u)
//   Reader<ControllerStatus> → "answered", for a sample whose recording has no control
//
// --lockstep: sample k+1 is sent only once the controller has answered sample k (a bounded
// wait; exit 3 on a timeout), so a fresh controller sees exactly the recorded sequence.
// Otherwise the samples go out at the recorded pace, --speed times faster.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <string>

#include "tools/metrics/atomic_file.h"
#include "tools/process/process_support.h"
#include "tools/process/transport_options.h"
#include "tools/replay/app/replayer.h"
#include "tools/replay/control_comparison.h"
#include "tools/replay/recording.h"

namespace {

using neurodmc::process::kExitBadConfig;
using neurodmc::process::kExitFailure;
using neurodmc::process::kExitOk;
using neurodmc::process::ShutdownSignal;
using neurodmc::replay::Recording;
using neurodmc::replay::ReplayOptions;

int Run(const ReplayOptions& options, const std::string& loop_id_given) {
  Recording recording;
  try {
    recording = neurodmc::replay::LoadReplayRecording(options);
    if (!options.lockstep) neurodmc::process::SecondsPerTimeUnit(recording.time_unit);
    if (!options.lockstep && recording.time_unit.empty()) {
      throw neurodmc::replay::RecordingError(
          options.input +
          ": the recording does not say its time unit: give --time-unit or "
          "--config (or replay with --lockstep)");
    }
  } catch (const std::exception& e) {  // RecordingError, a bad --config or --time-unit
    std::cerr << "neurodmc-replay: " << e.what() << "\n";
    return kExitBadConfig;
  }
  const std::string loop_id = !loop_id_given.empty()       ? loop_id_given
                              : !recording.loop_id.empty() ? recording.loop_id
                                                           : options.common.loop_id;
  const auto started = std::chrono::steady_clock::now();
  neurodmc::replay::Replayer replayer(options, recording, loop_id);
  const int code = replayer.Run();
  const double wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const neurodmc::replay::ControlComparison comparison = replayer.Compare();
  const auto& s = comparison.summary();
  std::cout << "replayed " << replayer.sent() << " of " << recording.samples.size()
            << " samples into loop '" << loop_id << "' in " << wall_seconds << " s: " << s.compared
            << " controls compared, max |du| = " << s.max_abs_diff
            << (s.max_abs_diff_sequence
                    ? " (sample " + std::to_string(*s.max_abs_diff_sequence) + ")"
                    : std::string())
            << ", " << s.mismatched << " beyond the tolerance " << options.tolerance << ", "
            << s.missing << " missing, " << s.unrecorded << " unrecorded" << std::endl;
  if (!options.out.empty()) {
    std::filesystem::create_directories(options.out);
    neurodmc::metrics::WriteTextFile(options.out + "/comparison.csv", comparison.Csv());
    neurodmc::metrics::WriteTextFile(options.out + "/summary.json",
                                     replayer.Summary(comparison, wall_seconds).dump(2) + "\n");
  }
  if (code != kExitOk) return code;
  if (options.expect_match && !ShutdownSignal::requested() &&
      (!s.all_match() || replayer.sent() < recording.samples.size())) {
    std::cerr << "neurodmc-replay: the replayed controls differ from the recorded ones ("
              << s.mismatched << " beyond the tolerance, " << s.missing << " missing)\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "neurodmc-replay: plays a recorded loop (a neurodmc-monitor SQLite log, or a CSV "
      "such as the monitor's exported trace.csv) back onto the topics, in lockstep or at "
      "the recorded pace, and compares the controls that come back with the recorded "
      "ones."};
  ReplayOptions options;
  neurodmc::process::AddCommonOptions(app, &options.common, /*config_required=*/false);
  app.get_option("--loop-id")
      ->description("the loop to replay into (default: the recorded one; loop1 for a CSV)");
  app.get_option("--config")
      ->description(
          "scenario YAML: only its plant's time unit is used, for a CSV without --time-unit");
  app.add_option("recording,--input", options.input, "the sample log (.sqlite) or CSV to replay")
      ->required();
  app.add_option("--source-loop", options.source_loop,
                 "the recorded loop to replay (default: the log's; needed for an --all-loops log)");
  app.add_flag("--lockstep", options.lockstep,
               "send sample k+1 only once the control answering sample k has come");
  app.add_option("--speed", options.speed, "without --lockstep: times the recorded pace")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--from", options.from, "first sequence number to replay");
  app.add_option("--to", options.to, "last sequence number to replay");
  app.add_option("--tolerance", options.tolerance,
                 "largest |du| that still matches (0: bit-identical)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--expect-match", options.expect_match,
               "exit 1 unless every recorded control is reproduced within the tolerance");
  app.add_option("--out", options.out, "write DIR/comparison.csv and DIR/summary.json");
  app.add_option("--time-unit", options.time_unit,
                 "the recording's time unit (s, min, h), for a CSV")
      ->check(CLI::IsMember({"s", "min", "h"}));
  app.add_option("--timeout", options.timeout, "seconds to wait for the answer to a sample")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--discovery-timeout", options.discovery_timeout,
                 "seconds to wait for the controller (and monitors) to appear")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--linger", options.linger,
                 "without --lockstep: seconds to wait for the last controls at the end")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--wait-readers", options.wait_readers,
                 "measurement readers to wait for before starting (controller + monitors)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  neurodmc::process::AddTransportOptions(app, &options.transport);
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  if (options.from > options.to) {
    std::cerr << "neurodmc-replay: --from " << options.from << " is after --to " << options.to
              << "\n";
    return kExitBadConfig;
  }
  const std::string loop_id_given = app.count("--loop-id") > 0 ? options.common.loop_id : "";
  return neurodmc::process::RunProcess("neurodmc-replay", [&] {
    neurodmc::process::SetUpLogging("replay", options.common.log_level);
    ShutdownSignal::Install();
    return Run(options, loop_id_given);
  });
}
