#pragma once

#include <optional>
#include <string>

#include "plant/signal_pattern.h"
#include "tools/config/plant_scenario.h"

namespace neurodmc::plant {

/// Which disturbance and set-point pattern a plant run follows, cycle after cycle.
enum class PatternKind {
  kTraining,        ///< the scenario's training pattern, repeated (Fig. 4a)
  kGeneralization,  ///< the same kind of pattern from the generalization seed (Fig. 4b)
  kRandom,          ///< new random set-point and disturbance steps every cycle (Fig. 9)
  kCsv,             ///< a pattern file, repeated
  kHold,            ///< disturbances and set points held at the operating point (step tests)
};

/// @throws config::ConfigError for an unknown name.
PatternKind ParsePatternKind(const std::string& name);

/// The schedule of every cycle of a run, as the in-process experiments make them, so that a
/// run over DDS sees the very same samples.
class RunSchedule {
 public:
  /// @throws config::ConfigError when the scenario lacks what the pattern needs.
  RunSchedule(const config::PlantScenario& scenario, PatternKind kind,
              const std::string& csv_path = {});

  /// The schedule of cycle c (0-based); the same object for repeated patterns.
  const SignalSchedule& Cycle(int cycle);
  int cycle_samples() const { return cycle_samples_; }

 private:
  PatternKind kind_;
  std::optional<RandomCycleSpec> random_;
  SignalSchedule current_;
  int current_cycle_ = -1;
  int cycle_samples_ = 0;
};

}  // namespace neurodmc::plant
