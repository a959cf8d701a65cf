#pragma once

// What the loop did, cycle by cycle of the disturbance pattern: the integral of the squared
// error (ISE = T·Σ (r − y)², in CV units² · min) and the mean |r − y| of each CV, and the
// summary JSON written at exit.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mixing_tank {

struct CycleRecord {
  std::array<double, 2> ise{0.0, 0.0};
  std::array<double, 2> mean_abs_error{0.0, 0.0};
  std::array<double, 2> max_abs_error{0.0, 0.0};
  int samples = 0;
};

class LoopRecord {
 public:
  LoopRecord(double sample_time_min, int cycle_samples)
      : sample_time_(sample_time_min), cycle_samples_(cycle_samples) {}

  // Sample k: the set point and the CVs as measured (and published).
  void Add(const std::array<double, 2>& setpoint, const std::array<double, 2>& measured);

  // The cycles completed so far (a partial last cycle is left out).
  const std::vector<CycleRecord>& cycles() const { return cycles_; }
  // Whether the last Add completed a cycle.
  bool cycle_just_completed() const { return current_.samples == 0 && !cycles_.empty(); }

 private:
  double sample_time_;
  int cycle_samples_;
  CycleRecord current_;
  std::vector<CycleRecord> cycles_;
};

// Everything the summary JSON holds besides the cycles.
struct RunFacts {
  std::string loop_id;
  std::string pattern;
  bool open_loop = false;
  double sample_time_min = 0.0;
  double time_scale = 0.0;
  int cycle_samples = 0;
  std::uint64_t samples = 0;
  std::array<double, 2> setpoint{0.0, 0.0};
  std::uint64_t late_controls = 0;     // came after the plant had moved on (the last one held)
  std::uint64_t missing_controls = 0;  // never came
  std::uint64_t malformed_controls = 0;
  std::uint64_t clamped_controls = 0;  // a flow outside [0, max]: the valve limited it
  std::array<double, 2> final_measured{0.0, 0.0};
  std::array<double, 2> final_flows{0.0, 0.0};
};

// Writes the summary (atomically: a temporary file renamed). Throws std::runtime_error.
void WriteSummary(const std::string& path, const RunFacts& facts, const LoopRecord& record);

}  // namespace mixing_tank
