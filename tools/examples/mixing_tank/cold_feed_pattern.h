#pragma once

// The cold-supply temperature over time: a pattern that repeats every cycle, so that a
// controller that learns can show it (the same disturbance, cycle after cycle).

#include <string>

namespace mixing_tank {

enum class PatternKind {
  kSteps,  // four 15-min levels per 60-min cycle: 24, 17, 23, 20 °C (the last the steady state)
  kSine,   // 20 + 4 sin(2π t / 60 min) °C
  kHold,   // 20 °C throughout
};

// Parses "steps", "sine" or "hold"; throws std::invalid_argument otherwise.
PatternKind ParsePatternKind(const std::string& name);

class ColdFeedPattern {
 public:
  ColdFeedPattern(PatternKind kind, double steady_state_c)
      : kind_(kind), steady_state_(steady_state_c) {}

  // The cold-supply temperature from plant time t [min] on, held for one sample.
  double At(double t_min) const;

  static constexpr double kCycleMin = 60.0;

 private:
  PatternKind kind_;
  double steady_state_;
};

}  // namespace mixing_tank
