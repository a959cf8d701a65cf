#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace neurodmc::replay {

/// How one replayed sample's control compares with the recorded one.
enum class ControlVerdict {
  kMatch,       ///< both there, max |Δu| ≤ tolerance
  kMismatch,    ///< both there, max |Δu| > tolerance (or other lengths)
  kMissing,     ///< recorded, but no control answered the replayed sample
  kUnrecorded,  ///< answered, but the recording has no control to compare with
  kNeither,     ///< neither (e.g. a rejected measurement answered by a status only)
};
const char* ToString(ControlVerdict verdict);

/// What the comparison found over a replay.
struct ComparisonSummary {
  std::uint64_t samples = 0;   ///< rows added
  std::uint64_t compared = 0;  ///< both controls there
  std::uint64_t matched = 0, mismatched = 0, missing = 0, unrecorded = 0;
  double max_abs_diff = 0.0;  ///< over the compared ones (∞ for other lengths)
  std::optional<std::uint64_t> max_abs_diff_sequence;  ///< where it was largest
  /// Every recorded control was answered and within the tolerance.
  bool all_match() const { return mismatched == 0 && missing == 0; }
};

/// Compares the replayed ControlAction.u of each sample with the recorded one. Δu is taken
/// element by element; NaN against NaN counts as equal (the recording's NaN was replayed),
/// NaN against a number as infinitely far. Not thread-safe.
class ControlComparison {
 public:
  /// @param tolerance the largest |Δu| that still matches (0: bit-identical values).
  /// @param input_names the MVs, for the CSV header (u1..un when they do not fit).
  explicit ControlComparison(double tolerance, std::vector<std::string> input_names = {});

  /// Adds sample @p sequence_number; returns its verdict.
  ControlVerdict Add(std::uint64_t sequence_number, double sample_time,
                     const std::optional<std::vector<double>>& recorded,
                     const std::optional<std::vector<double>>& replayed);

  const ComparisonSummary& summary() const { return summary_; }
  double tolerance() const { return tolerance_; }

  /// One line per sample: seq, time, u_recorded:NAME…, u_replayed:NAME…, max_abs_diff,
  /// verdict; numbers as exact text, empty fields where a control is absent.
  std::string Csv() const;

  /// max |a − b| over the elements (NaN = NaN); ∞ when the lengths differ.
  static double MaxAbsDiff(const std::vector<double>& a, const std::vector<double>& b);

 private:
  struct Row {
    std::uint64_t sequence_number;
    double sample_time;
    std::optional<std::vector<double>> recorded, replayed;
    std::optional<double> diff;
    ControlVerdict verdict;
  };
  double tolerance_;
  std::vector<std::string> input_names_;
  std::size_t width_ = 0;  // the longest control seen, for the CSV columns
  std::vector<Row> rows_;
  ComparisonSummary summary_;
};

}  // namespace neurodmc::replay
