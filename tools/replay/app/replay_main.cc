// neurodmc-replay: a recorded loop played back onto the topics.
//
//   ReadRecording (a neurodmc-monitor sample log, or a CSV)
//     → per sample k: Writer<SetPoint> (where it changed), Writer<Disturbance>, Writer<Measurement>
//   Reader<ControlAction>    → ControlInbox → ControlComparison (recorded u against replayed u)
//   Reader<ControllerStatus> → "answered", for a sample whose recording has no control
//
// --lockstep: sample k+1 is sent only once the controller has answered sample k (a bounded
// wait; exit 3 on a timeout), so a fresh controller sees exactly the recorded sequence.
// Otherwise the samples go out at the recorded pace, --speed times faster.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"
#include "tools/config/plant_scenario.h"
#include "tools/metrics/atomic_file.h"
#include "tools/process/process_support.h"
#include "tools/process/transport_options.h"
#include "tools/replay/control_comparison.h"
#include "tools/replay/read_recording.h"
#include "tools/replay/recording.h"
#include "tools/replay/replay_pace.h"

namespace {

using Clock = std::chrono::steady_clock;
using neurodmc::process::kExitBadConfig;
using neurodmc::process::kExitFailure;
using neurodmc::process::kExitOk;
using neurodmc::process::kExitTimeout;
using neurodmc::process::ShutdownSignal;
using neurodmc::replay::Recording;
using neurodmc::replay::ReplaySample;

struct Options {
  neurodmc::process::CommonOptions common;
  std::string input;
  std::string source_loop;
  bool lockstep = false;
  double speed = 1.0;
  std::uint64_t from = 0;
  std::uint64_t to = std::numeric_limits<std::uint64_t>::max();
  double tolerance = 0.0;
  bool expect_match = false;
  std::string out;
  std::string time_unit;
  double timeout = 10.0;
  double discovery_timeout = 15.0;
  double linger = 2.0;
  int wait_readers = 1;
  neurodmc::process::TransportOptions transport;
};

std::chrono::nanoseconds Seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

// The controls and statuses that came back, for the main thread to wait on and compare.
class ControlInbox {
 public:
  void PutControl(const neurodmc::ControlAction& action) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const std::uint64_t k = action.sequence_number();
      if (!controls_.emplace(k, action.u()).second) ++repeats_;  // a re-offered sample's
      if (!latest_control_ || k > *latest_control_) latest_control_ = k;
    }
    arrived_.notify_all();
  }
  void PutStatus(std::uint64_t sequence) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!latest_status_ || sequence > *latest_status_) latest_status_ = sequence;
    }
    arrived_.notify_all();
  }
  // Waits until sample `sequence` (or a later one) is answered: by a control when
  // `need_control`, else by a control or a status. False on timeout or a stop request.
  bool WaitForAnswer(std::uint64_t sequence, bool need_control, std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto answered = [&] {
      return (latest_control_ && *latest_control_ >= sequence) ||
             (!need_control && latest_status_ && *latest_status_ >= sequence);
    };
    arrived_.wait_for(lock, timeout, [&] { return answered() || ShutdownSignal::requested(); });
    return answered();
  }
  std::optional<std::vector<double>> Control(std::uint64_t sequence) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = controls_.find(sequence);
    if (it == controls_.end()) return std::nullopt;
    return it->second;
  }
  std::size_t repeats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return repeats_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::map<std::uint64_t, std::vector<double>> controls_;  // the first of each sample
  std::optional<std::uint64_t> latest_control_, latest_status_;
  std::size_t repeats_ = 0;
};

// The recording, narrowed to --from/--to; a bad one is a RecordingError.
Recording LoadRecording(const Options& options) {
  Recording recording = neurodmc::replay::ReadRecording(options.input, options.source_loop);
  if (options.from > 0 || options.to != std::numeric_limits<std::uint64_t>::max()) {
    recording = neurodmc::replay::SelectRange(recording, options.from, options.to);
  }
  if (!options.time_unit.empty()) {
    recording.time_unit = options.time_unit;
  } else if (recording.time_unit.empty() && !options.common.config.empty()) {
    recording.time_unit = neurodmc::config::LoadPlantScenario(options.common.config).plant.time_unit;
  }
  return recording;
}

class Replayer {
 public:
  Replayer(const Options& options, const Recording& recording, std::string loop_id)
      : options_(options),
        recording_(recording),
        loop_id_(std::move(loop_id)),
        participant_(options.common.domain,
                     neurodmc::process::ToParticipantOptions(options.transport, "neurodmc-replay")),
        measurement_writer_(participant_),
        disturbance_writer_(participant_),
        setpoint_writer_(participant_) {
    neurodmc::dds::ReaderOptions<neurodmc::ControlAction> on_control;
    on_control.on_sample = [this](const neurodmc::ControlAction& action, const auto&) {
      if (action.loop_id() == loop_id_) inbox_.PutControl(action);
    };
    neurodmc::dds::ReaderOptions<neurodmc::ControllerStatus> on_status;
    on_status.on_sample = [this](const neurodmc::ControllerStatus& status, const auto&) {
      if (status.loop_id() == loop_id_) inbox_.PutStatus(status.sequence_number());
    };
    control_reader_.emplace(participant_, std::move(on_control));
    status_reader_.emplace(participant_, std::move(on_status));
  }

  int Run() {
    const std::size_t total = recording_.samples.size();
    spdlog::info(
        "{} samples of {}{} → loop '{}' on domain {} ({}); waiting for {} reader(s) and "
        "a controller",
        total, recording_.source,
        recording_.loop_id.empty() ? "" : " (loop '" + recording_.loop_id + "')", loop_id_,
        options_.common.domain,
        options_.lockstep ? std::string("lockstep")
                          : fmt::format("×{} the recorded pace", options_.speed),
        options_.wait_readers);
    // Samples written before discovery are lost: wait for the controller, as the plant does.
    const auto discovery = Seconds(options_.discovery_timeout);
    if (!measurement_writer_.WaitForMatch(discovery, options_.wait_readers) ||
        !disturbance_writer_.WaitForMatch(discovery, options_.wait_readers) ||
        !setpoint_writer_.WaitForMatch(discovery, 1) ||
        !control_reader_->WaitForMatch(discovery, 1)) {
      if (ShutdownSignal::requested()) return kExitOk;
      spdlog::error("no controller found within {} s on domain {}", options_.discovery_timeout,
                    options_.common.domain);
      return kExitTimeout;
    }
    std::vector<double> offsets;
    if (!options_.lockstep) {
      offsets = neurodmc::replay::WallClockOffsets(
          recording_, neurodmc::process::SecondsPerTimeUnit(recording_.time_unit), options_.speed);
    }
    const auto control_timeout = Seconds(options_.timeout);
    Clock::time_point start = Clock::now();
    sent_ = 0;
    for (std::size_t i = 0; i < total && !ShutdownSignal::requested(); ++i) {
      const ReplaySample& sample = recording_.samples[i];
      if (!options_.lockstep && i > 0) {
        ShutdownSignal::WaitFor(start + Seconds(offsets[i]) - Clock::now());
        if (ShutdownSignal::requested()) break;
      }
      if (!Publish(sample, control_timeout)) return kExitFailure;
      ++sent_;
      // Sample 0 is a handshake in both modes, as for the plant (discovery is not symmetric);
      // the recorded pace starts once the controller has answered it.
      if (options_.lockstep || i == 0) {
        const int code = AwaitAnswer(sample, control_timeout);
        if (code != kExitOk) return code;
        start = Clock::now();
      }
      if ((i + 1) % std::max<std::size_t>(1, total / 10) == 0) {
        spdlog::info("sample {}/{} (sequence {})", i + 1, total, sample.sequence_number);
      }
    }
    // Real time: the last controls may still be on their way.
    bool last_answered = options_.lockstep;
    if (!options_.lockstep && sent_ > 0 && !ShutdownSignal::requested()) {
      const ReplaySample& last = recording_.samples[sent_ - 1];
      last_answered = inbox_.WaitForAnswer(last.sequence_number, last.recorded_u.has_value(),
                                           Seconds(options_.linger));
      if (!last_answered)
        spdlog::warn("the last sample was not answered within {} s", options_.linger);
    }
    // An answered last sample reached the controller; other readers (monitors) may still
    // be taking theirs. (The acknowledgment of the last one can take a heartbeat period.)
    if ((!last_answered || options_.wait_readers > 1) && !ShutdownSignal::requested() &&
        !measurement_writer_.WaitForAcknowledgments(std::chrono::seconds(5))) {
      spdlog::warn("not every measurement was acknowledged before exit");
    }
    spdlog::info("done: {} samples sent, {} answers to re-offered samples", sent_,
                 inbox_.repeats());
    return kExitOk;
  }

  // The recorded controls of the samples sent, against those that came back.
  neurodmc::replay::ControlComparison Compare() const {
    neurodmc::replay::ControlComparison comparison(options_.tolerance, recording_.input_names);
    for (std::size_t i = 0; i < sent_; ++i) {
      const ReplaySample& sample = recording_.samples[i];
      comparison.Add(sample.sequence_number, sample.sample_time, sample.recorded_u,
                     inbox_.Control(sample.sequence_number));
    }
    return comparison;
  }
  std::size_t sent() const { return sent_; }
  std::size_t repeats() const { return inbox_.repeats(); }

 private:
  bool Publish(const ReplaySample& sample, std::chrono::nanoseconds ack_timeout) {
    if (sample.set_point) {
      setpoint_.loop_id(loop_id_);
      setpoint_.sample_time(sample.sample_time);
      setpoint_.values(*sample.set_point);
      if (!setpoint_writer_.Write(setpoint_)) {
        spdlog::error("set point write failed at sample {}", sample.sequence_number);
        return false;
      }
      // The controller must hold the new set point before this sample's measurement comes.
      if (!setpoint_writer_.WaitForAcknowledgments(ack_timeout)) {
        spdlog::warn("set point at sample {} not acknowledged", sample.sequence_number);
      }
    }
    measurement_.loop_id(loop_id_);
    measurement_.sequence_number(sample.sequence_number);
    measurement_.sample_time(sample.sample_time);
    measurement_.values(sample.measurement);
    if (sample.disturbance) {
      disturbance_.loop_id(loop_id_);
      disturbance_.sequence_number(sample.sequence_number);
      disturbance_.sample_time(sample.sample_time);
      disturbance_.values(*sample.disturbance);
      if (!disturbance_writer_.Write(disturbance_)) {
        spdlog::error("disturbance write failed at sample {}", sample.sequence_number);
        return false;
      }
    }
    if (!measurement_writer_.Write(measurement_)) {
      spdlog::error("measurement write failed at sample {}", sample.sequence_number);
      return false;
    }
    return true;
  }

  // Waits for the answer to `sample`, offering it again every second (a controller that
  // started late, or whose control writer had not matched yet, missed it).
  int AwaitAnswer(const ReplaySample& sample, std::chrono::nanoseconds timeout) {
    // A sample recorded without a control (e.g. rejected) is answered by a status only.
    const bool need_control = sample.recorded_u.has_value();
    const Clock::time_point give_up = Clock::now() + timeout;
    const auto slice = [&] {
      return std::min<std::chrono::nanoseconds>(give_up - Clock::now(), std::chrono::seconds(1));
    };
    bool answered = inbox_.WaitForAnswer(sample.sequence_number, need_control, slice());
    while (!answered && Clock::now() < give_up && !ShutdownSignal::requested()) {
      spdlog::debug("sample {} not answered yet: publishing it again", sample.sequence_number);
      if (!Publish(ReplaySample{sample.sequence_number, sample.sample_time, sample.measurement,
                                sample.disturbance, std::nullopt, std::nullopt},
                   timeout)) {
        return kExitFailure;
      }
      answered = inbox_.WaitForAnswer(sample.sequence_number, need_control, slice());
    }
    if (answered || ShutdownSignal::requested()) return kExitOk;
    spdlog::error(
        "no {} answered sample {} within {} s (is a controller running on domain {} "
        "for loop '{}'?)",
        need_control ? "control" : "control or status", sample.sequence_number, options_.timeout,
        options_.common.domain, loop_id_);
    return kExitTimeout;
  }

  const Options& options_;
  const Recording& recording_;
  const std::string loop_id_;
  ControlInbox inbox_;
  neurodmc::dds::Participant participant_;
  neurodmc::dds::TypedWriter<neurodmc::Measurement> measurement_writer_;
  neurodmc::dds::TypedWriter<neurodmc::Disturbance> disturbance_writer_;
  neurodmc::dds::TypedWriter<neurodmc::SetPoint> setpoint_writer_;
  std::optional<neurodmc::dds::TypedReader<neurodmc::ControlAction>> control_reader_;
  std::optional<neurodmc::dds::TypedReader<neurodmc::ControllerStatus>> status_reader_;
  neurodmc::Measurement measurement_;
  neurodmc::Disturbance disturbance_;
  neurodmc::SetPoint setpoint_;
  std::size_t sent_ = 0;
};

nlohmann::ordered_json Summary(const Options& options, const Recording& recording,
                               const std::string& loop_id, const Replayer& replayer,
                               const neurodmc::replay::ControlComparison& comparison,
                               double wall_seconds) {
  const neurodmc::replay::ComparisonSummary& s = comparison.summary();
  nlohmann::ordered_json j;
  j["source"] = recording.source;
  j["source_loop"] = recording.loop_id;
  j["loop_id"] = loop_id;
  j["domain"] = options.common.domain;
  j["mode"] = options.lockstep ? "lockstep" : "paced";
  j["speed"] = options.speed;
  j["samples_in_recording"] = recording.samples.size();
  j["samples_sent"] = replayer.sent();
  j["skipped_rows"] = recording.skipped;
  j["repeated_answers"] = replayer.repeats();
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

int Run(const Options& options, const std::string& loop_id_given) {
  Recording recording;
  try {
    recording = LoadRecording(options);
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
  const Clock::time_point started = Clock::now();
  Replayer replayer(options, recording, loop_id);
  const int code = replayer.Run();
  const double wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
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
    neurodmc::metrics::WriteTextFile(
        options.out + "/summary.json",
        Summary(options, recording, loop_id, replayer, comparison, wall_seconds).dump(2) + "\n");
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
  Options options;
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
  CLI11_PARSE(app, argc, argv);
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
