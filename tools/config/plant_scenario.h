#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "tools/config/plant_file.h"

namespace neurodmc::config {

/// Cycles of random steps: a repeated training pattern (Fig. 4a) of M random disturbance
/// steps in one cycle, or the base of RandomConfig.
struct StepPatternConfig {
  double cycle_duration = 0.0;  ///< in the plant's time unit
  int steps = 0;
  Eigen::VectorXd disturbance_amplitude;
  std::uint64_t seed = 0;
  int cycles = 0;
};
using TrainingConfig = StepPatternConfig;

/// Random set-point and disturbance steps, new every cycle (Fig. 9).
struct RandomConfig : StepPatternConfig {
  Eigen::VectorXd setpoint_amplitude;
};

/// The part of a scenario a plant process needs: the plant file and the disturbance and
/// set-point patterns it runs (the `plant:` key and `experiments.training`,
/// `experiments.generalization`, `experiments.random`). It knows nothing of the controller,
/// so a plant links neither the controller nor the learner.
struct PlantScenario {
  std::string path;
  PlantFile plant;
  TrainingConfig training;
  std::uint64_t generalization_seed = 0;  ///< a pattern like training's, another seed
  std::optional<RandomConfig> random;

  /// Samples in one cycle of `duration`.
  int SamplesIn(double duration) const;
};

/// @throws ConfigError naming the file, the key and the reason, for every bad value.
PlantScenario LoadPlantScenario(const std::string& path);

}  // namespace neurodmc::config
