#include "tools/replay/app/replayer.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <utility>
#include <vector>

#include "common/duration.h"
#include "plant/app/plant_runner.h"
#include "plant/app/run_clock.h"
#include "tools/config/plant_scenario.h"
#include "tools/replay/read_recording.h"
#include "tools/replay/recording_source.h"
#include "tools/replay/replay_pace.h"

namespace neurodmc::replay {

Recording LoadReplayRecording(const ReplayOptions& options) {
  Recording recording = ReadRecording(options.input, options.source_loop);
  if (options.from > 0 || options.to != std::numeric_limits<std::uint64_t>::max()) {
    recording = SelectRange(recording, options.from, options.to);
  }
  if (!options.time_unit.empty()) {
    recording.time_unit = options.time_unit;
  } else if (recording.time_unit.empty() && !options.common.config.empty()) {
    recording.time_unit = config::LoadPlantScenario(options.common.config).plant.time_unit;
  }
  return recording;
}

Replayer::Replayer(const ReplayOptions& options, const Recording& recording, std::string loop_id)
    : options_(options),
      recording_(recording),
      loop_id_(std::move(loop_id)),
      participant_(options.common.domain,
                   process::ToParticipantOptions(options.transport, "neurodmc-replay")),
      ports_(participant_, loop_id_) {}

int Replayer::Run() {
  participant_.Enable();  // every endpoint exists: discovery may start
  spdlog::info(
      "{} samples of {}{} → loop '{}' on domain {} ({}); waiting for {} reader(s) and "
      "a controller",
      recording_.samples.size(), recording_.source,
      recording_.loop_id.empty() ? "" : " (loop '" + recording_.loop_id + "')", loop_id_,
      options_.common.domain,
      options_.lockstep ? std::string("lockstep")
                        : fmt::format("×{} the recorded pace", options_.speed),
      options_.wait_readers);
  plant::SteadyRunClock clock;
  // Samples written before discovery are lost: wait for the controller, as the plant does.
  if (!ports_.WaitForPeers(clock.Now() + FromSeconds(options_.discovery_timeout),
                           options_.wait_readers)) {
    if (clock.StopRequested()) return process::kExitOk;
    spdlog::error("no controller found within {} s on domain {}", options_.discovery_timeout,
                  options_.common.domain);
    return process::kExitTimeout;
  }
  std::vector<double> offsets;
  if (!options_.lockstep) {
    offsets = WallClockOffsets(recording_, process::SecondsPerTimeUnit(recording_.time_unit),
                               options_.speed);
  }
  RecordingSource source(recording_, std::move(offsets));
  plant::PlantRunnerOptions run_options;
  run_options.lockstep = options_.lockstep;
  run_options.timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(options_.timeout));
  run_options.timeout_hint = fmt::format(" (is a controller running on domain {} for loop '{}'?)",
                                         options_.common.domain, loop_id_);
  plant::PlantRunner runner(source, ports_, clock, run_options);
  const plant::PlantRunResult& result = runner.Run();
  sent_ = static_cast<std::size_t>(result.published);
  if (result.status != plant::PlantRunStatus::kDone &&
      result.status != plant::PlantRunStatus::kStopped) {
    return plant::ExitCodeOf(result.status);
  }
  if (!clock.StopRequested()) AwaitTheLastAnswers();
  spdlog::info("done: {} samples sent, {} answers to re-offered samples", sent_, repeats());
  return process::kExitOk;
}

void Replayer::AwaitTheLastAnswers() {
  // Real time: the last controls may still be on their way.
  bool last_answered = options_.lockstep;
  if (!options_.lockstep && sent_ > 0) {
    const ReplaySample& last = recording_.samples[sent_ - 1];
    last_answered = ports_.inbox().WaitForAnswer(
        last.sequence_number, !last.recorded_u.has_value(),
        std::chrono::steady_clock::now() + FromSeconds(options_.linger));
    if (!last_answered) {
      spdlog::warn("the last sample was not answered within {} s", options_.linger);
    }
  }
  // Every reader should have the last samples and the end of the run (the PlantRunner
  // announced it). The acknowledgment can take a heartbeat period.
  if (!ports_.writers().WaitSamplesAcknowledged(std::chrono::seconds(5))) {
    spdlog::warn("not every measurement was acknowledged before exit");
  }
}

ControlComparison Replayer::Compare() const {
  ControlComparison comparison(options_.tolerance, recording_.input_names);
  for (std::size_t i = 0; i < sent_; ++i) {
    const ReplaySample& sample = recording_.samples[i];
    comparison.Add(sample.sequence_number, sample.sample_time, sample.recorded_u,
                   ports_.inbox().Control(sample.sequence_number));
  }
  return comparison;
}

nlohmann::ordered_json Replayer::Summary(const ControlComparison& comparison,
                                         double wall_seconds) const {
  const ComparisonSummary& s = comparison.summary();
  nlohmann::ordered_json j;
  j["source"] = recording_.source;
  j["source_loop"] = recording_.loop_id;
  j["loop_id"] = loop_id_;
  j["domain"] = options_.common.domain;
  j["mode"] = options_.lockstep ? "lockstep" : "paced";
  j["speed"] = options_.speed;
  j["samples_in_recording"] = recording_.samples.size();
  j["samples_sent"] = sent_;
  j["skipped_rows"] = recording_.skipped;
  j["repeated_answers"] = repeats();
  j["compared"] = s.compared;
  j["matched"] = s.matched;
  j["mismatched"] = s.mismatched;
  j["missing"] = s.missing;
  j["unrecorded"] = s.unrecorded;
  j["max_abs_diff"] = s.max_abs_diff;  // ∞ (other lengths) is written as null
  j["max_abs_diff_seq"] =
      s.max_abs_diff_sequence ? nlohmann::ordered_json(*s.max_abs_diff_sequence) : nullptr;
  j["tolerance"] = comparison.tolerance();
  j["all_match"] = s.all_match();
  j["wall_seconds"] = wall_seconds;
  return j;
}

}  // namespace neurodmc::replay
