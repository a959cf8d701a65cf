#include "tools/replay/control_comparison.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tools/monitor/vector_text.h"

namespace neurodmc::replay {

const char* ToString(ControlVerdict verdict) {
  switch (verdict) {
    case ControlVerdict::kMatch:
      return "match";
    case ControlVerdict::kMismatch:
      return "mismatch";
    case ControlVerdict::kMissing:
      return "missing";
    case ControlVerdict::kUnrecorded:
      return "unrecorded";
    case ControlVerdict::kNeither:
      return "neither";
  }
  return "?";
}

ControlComparison::ControlComparison(double tolerance, std::vector<std::string> input_names)
    : tolerance_(tolerance), input_names_(std::move(input_names)), width_(input_names_.size()) {}

double ControlComparison::MaxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double largest = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i]) && std::isnan(b[i])) continue;
    const double diff = std::abs(a[i] - b[i]);
    largest = std::isnan(diff) ? std::numeric_limits<double>::infinity() : std::max(largest, diff);
  }
  return largest;
}

ControlVerdict ControlComparison::Add(std::uint64_t sequence_number, double sample_time,
                                      const std::optional<std::vector<double>>& recorded,
                                      const std::optional<std::vector<double>>& replayed) {
  Row row{sequence_number, sample_time, recorded, replayed, std::nullopt, ControlVerdict::kNeither};
  ++summary_.samples;
  if (recorded && replayed) {
    const double diff = MaxAbsDiff(*recorded, *replayed);
    row.diff = diff;
    ++summary_.compared;
    if (!summary_.max_abs_diff_sequence || diff > summary_.max_abs_diff) {
      summary_.max_abs_diff = diff;
      summary_.max_abs_diff_sequence = sequence_number;
    }
    row.verdict = diff <= tolerance_ ? ControlVerdict::kMatch : ControlVerdict::kMismatch;
    ++(row.verdict == ControlVerdict::kMatch ? summary_.matched : summary_.mismatched);
  } else if (recorded) {
    row.verdict = ControlVerdict::kMissing;
    ++summary_.missing;
  } else if (replayed) {
    row.verdict = ControlVerdict::kUnrecorded;
    ++summary_.unrecorded;
  }
  if (recorded) width_ = std::max(width_, recorded->size());
  if (replayed) width_ = std::max(width_, replayed->size());
  rows_.push_back(std::move(row));
  return rows_.back().verdict;
}

std::string ControlComparison::Csv() const {
  std::vector<std::string> names = input_names_;
  if (names.size() != width_) {
    names.clear();
    for (std::size_t i = 0; i < width_; ++i) names.push_back("u" + std::to_string(i + 1));
  }
  std::string text = "seq,time";
  for (const std::string& name : names) text += ",u_recorded:" + name;
  for (const std::string& name : names) text += ",u_replayed:" + name;
  text += ",max_abs_diff,verdict\n";
  auto fields = [&](const std::optional<std::vector<double>>& u) {
    std::string out;
    for (std::size_t i = 0; i < width_; ++i) {
      out += ',';
      if (u && i < u->size()) out += monitor::FormatExact((*u)[i]);
    }
    return out;
  };
  for (const Row& row : rows_) {
    text += std::to_string(row.sequence_number) + "," + monitor::FormatExact(row.sample_time) +
            fields(row.recorded) + fields(row.replayed) + "," +
            (row.diff ? monitor::FormatExact(*row.diff) : std::string()) + "," +
            ToString(row.verdict) + "\n";
  }
  return text;
}

}  // namespace neurodmc::replay
