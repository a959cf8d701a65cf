#include "tools/replay/csv_recording.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace neurodmc::replay {

namespace {

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// The columns of one signal group ("y:", "d:", ...) in header order, with their names.
struct Group {
  std::vector<int> columns;
  std::vector<std::string> names;
};

Group FindGroup(const std::vector<std::string>& header, const std::string& prefix) {
  Group group;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i].rfind(prefix, 0) == 0) {
      group.columns.push_back(static_cast<int>(i));
      group.names.push_back(header[i].substr(prefix.size()));
    }
  }
  return group;
}

class RowReader {
 public:
  RowReader(std::string path, int line, std::vector<std::string> fields)
      : path_(std::move(path)), line_(line), fields_(std::move(fields)) {}

  const std::string& Field(int column) const {
    static const std::string kEmpty;
    return column < static_cast<int>(fields_.size()) ? fields_[column] : kEmpty;
  }
  double Number(int column, const std::string& what) const {
    const std::string& text = Field(column);
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size())
      Fail("bad number '" + text + "' for " + what);
    return value;
  }
  // All of the group's fields, or nothing when all are empty; some empty is an error.
  std::optional<std::vector<double>> Vector(const Group& group, const std::string& what) const {
    std::size_t empty = 0;
    for (int c : group.columns) empty += Field(c).empty() ? 1 : 0;
    if (group.columns.empty() || empty == group.columns.size()) return std::nullopt;
    if (empty > 0) Fail(std::to_string(empty) + " of the " + what + " fields are empty");
    std::vector<double> values;
    for (std::size_t i = 0; i < group.columns.size(); ++i) {
      values.push_back(Number(group.columns[i], what + ":" + group.names[i]));
    }
    return values;
  }
  [[noreturn]] void Fail(const std::string& reason) const {
    throw RecordingError(path_ + ":" + std::to_string(line_) + ": " + reason);
  }

 private:
  std::string path_;
  int line_;
  std::vector<std::string> fields_;
};

// The same values, NaN equal to NaN: a set point that did not change is not sent again.
bool SameValues(const std::vector<double>& a, const std::vector<double>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); });
}

}  // namespace

Recording ReadCsvRecording(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RecordingError(path + ": cannot open the file");
  std::string line;
  if (!std::getline(in, line)) throw RecordingError(path + ": empty file (no header line)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = SplitFields(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw RecordingError(path + ": no '" + name + "' column in the header");
    return static_cast<int>(it - header.begin());
  };
  const int seq_column = column("seq");
  const int time_column = column("time");
  const Group y = FindGroup(header, "y:"), d = FindGroup(header, "d:"), r = FindGroup(header, "r:"),
              u = FindGroup(header, "u:");
  if (y.columns.empty()) throw RecordingError(path + ": no 'y:NAME' column in the header");

  Recording recording;
  recording.source = path;
  recording.input_names = u.names;
  std::map<std::uint64_t, ReplaySample> by_sequence;
  std::map<std::uint64_t, std::optional<std::vector<double>>> set_points;
  for (int number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const RowReader row(path, number, SplitFields(line));
    const double seq = row.Number(seq_column, "seq");
    if (!(seq >= 0) || seq != std::floor(seq) || seq > 9.007199254740992e15) {
      row.Fail("seq must be a non-negative integer, not '" + row.Field(seq_column) + "'");
    }
    const auto sequence = static_cast<std::uint64_t>(seq);
    if (by_sequence.count(sequence) || set_points.count(sequence)) {
      row.Fail("sequence number " + std::to_string(sequence) + " appears twice");
    }
    std::optional<std::vector<double>> measurement = row.Vector(y, "y");
    set_points[sequence] = row.Vector(r, "r");
    if (!measurement) {
      ++recording.skipped;
      continue;
    }
    ReplaySample& sample = by_sequence[sequence];
    sample.sequence_number = sequence;
    sample.sample_time = row.Number(time_column, "time");
    sample.measurement = std::move(*measurement);
    sample.disturbance = row.Vector(d, "d");
    sample.recorded_u = row.Vector(u, "u");
  }
  if (by_sequence.empty()) throw RecordingError(path + ": no row with a measurement");
  // A set point is sent where it changes, also when it changed on a skipped row.
  std::optional<std::vector<double>> last_sent, pending;
  for (auto& [sequence, r_value] : set_points) {
    if (r_value) pending = r_value;
    auto sample = by_sequence.find(sequence);
    if (sample == by_sequence.end() || !pending) continue;
    if (!last_sent || !SameValues(*last_sent, *pending)) {
      sample->second.set_point = pending;
      last_sent = pending;
    }
  }
  for (auto& entry : by_sequence) recording.samples.push_back(std::move(entry.second));
  if (recording.samples.size() >= 2) {
    recording.sample_time = recording.samples[1].sample_time - recording.samples[0].sample_time;
  }
  return recording;
}

}  // namespace neurodmc::replay
