#pragma once

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "idl/participant.h"
#include "tools/process/process_support.h"
#include "tools/process/transport_options.h"
#include "tools/replay/app/replay_ports.h"
#include "tools/replay/control_comparison.h"
#include "tools/replay/recording.h"

namespace neurodmc::replay {

/// What neurodmc-replay is asked to do (its command line).
struct ReplayOptions {
  process::CommonOptions common;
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
  process::TransportOptions transport;
};

/// The recording, narrowed to --from/--to, with its time unit (from --time-unit, the log,
/// or the --config scenario's plant).
/// @throws RecordingError for a bad recording; config::ConfigError for a bad --config.
Recording LoadReplayRecording(const ReplayOptions& options);

/// A recording played back onto one loop's topics by a PlantRunner (RecordingSource on
/// ReplayPorts), and the controls that came back compared with the recorded ones.
class Replayer {
 public:
  /// The options and the recording must outlive the replayer.
  /// @throws std::runtime_error when Fast DDS refuses an entity.
  Replayer(const ReplayOptions& options, const Recording& recording, std::string loop_id);

  /// Waits for the controller, plays every sample, lets the last answers come. Returns the
  /// process exit code (3: no controller, or a sample unanswered in lockstep).
  int Run();

  /// The recorded controls of the samples sent, against those that came back.
  ControlComparison Compare() const;
  /// The replay's summary.json.
  nlohmann::ordered_json Summary(const ControlComparison& comparison, double wall_seconds) const;

  std::size_t sent() const { return sent_; }
  std::size_t repeats() const { return ports_.inbox().repeats(); }

 private:
  void AwaitTheLastAnswers();

  const ReplayOptions& options_;
  const Recording& recording_;
  const std::string loop_id_;
  dds::Participant participant_;
  ReplayPorts ports_;
  std::size_t sent_ = 0;
};

}  // namespace neurodmc::replay
