#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace neurodmc::replay {

/// A recording that cannot be replayed: a missing or unreadable file, an empty log, a loop
/// that is not in it, a malformed CSV. The shell reports it on one line with exit code 2.
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One sample k of a loop as it was on the wire (absolute engineering values, whatever the
/// recording's convention was: replay plays what was recorded).
struct ReplaySample {
  std::uint64_t sequence_number = 0;
  double sample_time = 0.0;         ///< plant time, in the recording's time unit (NaN if unknown)
  std::vector<double> measurement;  ///< Measurement.values (the CVs)
  std::vector<double> applied_u;    ///< Measurement.applied_u (the readback); empty: none
  std::optional<std::vector<double>> disturbance;  ///< Disturbance.values, when recorded
  /// The SetPoint to publish before this sample's measurement, when it changed here.
  std::optional<std::vector<double>> set_point;
  /// ControlAction.u that answered this sample in the recording, when recorded.
  std::optional<std::vector<double>> recorded_u;
};

/// What a recording holds about one loop, in sequence order, one sample per sequence number
/// (the first of each: a lockstep plant re-offers an unanswered sample, a controller may
/// answer it twice).
struct Recording {
  std::string source;                    ///< the file it was read from
  std::string loop_id;                   ///< the recorded loop ("" for a CSV, which does not say)
  std::string time_unit;                 ///< "s", "min", "h"; "" when the recording does not say
  double sample_time = 0.0;              ///< nominal, in time_unit (0 when unknown)
  std::vector<std::string> input_names;  ///< the MVs, for the comparison's columns
  std::vector<ReplaySample> samples;
  /// Samples of the file that could not be replayed (a CSV row without a measurement).
  std::uint64_t skipped = 0;
};

/// The samples with from ≤ sequence number ≤ to. The first one kept carries the set point in
/// force there (the latest one at or before it), so that a partial replay starts from it.
/// @throws RecordingError when no sample is in the range.
Recording SelectRange(const Recording& recording, std::uint64_t from, std::uint64_t to);

}  // namespace neurodmc::replay
