#include "plant/signal_pattern.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/random.h"

namespace neurodmc::plant {

Eigen::MatrixXd RandomSteps(int num_samples, int num_steps, const Eigen::VectorXd& amplitude,
                            std::uint64_t seed) {
  if (num_samples < 1 || num_steps < 1 || num_steps > num_samples) {
    throw std::invalid_argument("random steps need 1 ≤ steps ≤ samples, got " +
                                std::to_string(num_steps) + " steps in " +
                                std::to_string(num_samples) + " samples");
  }
  if (!amplitude.allFinite() || (amplitude.array() < 0.0).any()) {
    throw std::invalid_argument("random step amplitudes must be finite and ≥ 0");
  }
  Rng rng(seed);
  Eigen::MatrixXd levels(num_samples, amplitude.size());
  const int segment = num_samples / num_steps;
  for (int step = 0; step < num_steps; ++step) {
    const int begin = step * segment;
    const int end = step + 1 == num_steps ? num_samples : begin + segment;
    for (int channel = 0; channel < amplitude.size(); ++channel) {
      const double level = UniformReal(rng, -amplitude(channel), amplitude(channel));
      levels.col(channel).segment(begin, end - begin).setConstant(level);
    }
  }
  return levels;
}

SignalSchedule MakeTrainingPattern(const TrainingPatternSpec& spec, int num_outputs) {
  SignalSchedule schedule;
  schedule.disturbance =
      RandomSteps(spec.num_samples, spec.num_steps, spec.disturbance_amplitude, spec.seed);
  schedule.setpoint = Eigen::MatrixXd::Zero(spec.num_samples, num_outputs);
  return schedule;
}

SignalSchedule MakeRandomCycle(const RandomCycleSpec& spec, int cycle) {
  // Two streams per cycle, decorrelated by a large odd multiplier (SplitMix64's).
  const std::uint64_t base = spec.seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(cycle);
  SignalSchedule schedule;
  schedule.disturbance =
      RandomSteps(spec.num_samples, spec.num_steps, spec.disturbance_amplitude, base);
  schedule.setpoint =
      RandomSteps(spec.num_samples, spec.num_steps, spec.setpoint_amplitude, base ^ 0xA5A5A5A5ULL);
  return schedule;
}

SignalSchedule ReadPatternCsv(const std::string& path, double sample_time, int num_disturbances,
                              int num_outputs) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the pattern file");
  auto fail = [&](int line, const std::string& reason) {
    return std::runtime_error(path + ":" + std::to_string(line) + ": " + reason);
  };
  std::string text;
  if (!std::getline(in, text)) throw fail(1, "empty file; expected a header line");

  std::vector<double> times;
  std::vector<std::vector<double>> rows;
  int line = 1;
  std::size_t width = 0;
  while (std::getline(in, text)) {
    ++line;
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::stringstream fields(text);
    std::string field;
    std::vector<double> values;
    while (std::getline(fields, field, ',')) {
      char* end = nullptr;
      const double value = std::strtod(field.c_str(), &end);
      while (end && (*end == ' ' || *end == '\t' || *end == '\r')) ++end;
      if (end == field.c_str() || (end && *end != '\0')) {
        throw fail(line, "'" + field + "' is not a number");
      }
      if (!std::isfinite(value)) throw fail(line, "non-finite value '" + field + "'");
      values.push_back(value);
    }
    const std::size_t without_setpoints = 1 + static_cast<std::size_t>(num_disturbances);
    const std::size_t with_setpoints = without_setpoints + static_cast<std::size_t>(num_outputs);
    if (values.size() != without_setpoints && values.size() != with_setpoints) {
      throw fail(line, "expected " + std::to_string(without_setpoints) + " or " +
                           std::to_string(with_setpoints) + " columns (time, " +
                           std::to_string(num_disturbances) + " disturbances[, " +
                           std::to_string(num_outputs) + " set points]), got " +
                           std::to_string(values.size()));
    }
    if (width == 0) width = values.size();
    if (values.size() != width) throw fail(line, "column count changes within the file");
    if (times.empty() && values[0] != 0.0) throw fail(line, "the first time must be 0");
    if (!times.empty() && values[0] <= times.back()) throw fail(line, "times must rise");
    times.push_back(values[0]);
    rows.push_back(std::move(values));
  }
  if (rows.empty()) throw fail(line, "no data rows");

  // A pattern is held in memory, a row per sample: a last time that makes more samples than
  // a pattern has (a time column in another unit, a typo of digits) is refused, not
  // allocated (found by tests/fuzz: 5e14 min ran the reader out of memory).
  const double length = std::round(times.back() / sample_time);
  if (!(length <= static_cast<double>(kMaxPatternSamples))) {
    std::ostringstream why;
    why << "the last time " << times.back() << " makes " << length << " samples of " << sample_time
        << ", more than " << kMaxPatternSamples
        << " (is the time column in the plant's time unit?)";
    throw fail(line, why.str());
  }
  const int samples = std::max(1, static_cast<int>(length));
  SignalSchedule schedule;
  schedule.disturbance = Eigen::MatrixXd::Zero(samples, num_disturbances);
  schedule.setpoint = Eigen::MatrixXd::Zero(samples, num_outputs);
  std::size_t row = 0;
  for (int k = 0; k < samples; ++k) {
    const double t = k * sample_time;
    while (row + 1 < rows.size() && rows[row + 1][0] <= t + 1e-9 * sample_time) ++row;
    for (int i = 0; i < num_disturbances; ++i) schedule.disturbance(k, i) = rows[row][1 + i];
    if (width > 1 + static_cast<std::size_t>(num_disturbances)) {
      for (int i = 0; i < num_outputs; ++i) {
        schedule.setpoint(k, i) = rows[row][1 + num_disturbances + i];
      }
    }
  }
  return schedule;
}

}  // namespace neurodmc::plant
