#include "tools/config/plant_scenario.h"

#include <algorithm>
#include <cmath>

#include "tools/config/config_node.h"
#include "tools/config/file_schemas.h"

namespace neurodmc::config {

namespace {

StepPatternConfig ReadStepPattern(const ConfigNode& node, const PlantFile& plant) {
  StepPatternConfig config;
  config.cycle_duration = node["cycle_duration"].AsPositiveDouble();
  config.steps = node["steps"].AsPositiveInt();
  config.disturbance_amplitude = node["disturbance_amplitude"].AsVector(plant.num_disturbances());
  if ((config.disturbance_amplitude.array() < 0.0).any()) {
    node["disturbance_amplitude"].Fail("must be ≥ 0");
  }
  config.seed = node["seed"].AsSeed();
  config.cycles = node["cycles"].AsPositiveInt();
  return config;
}

RandomConfig ReadRandom(const ConfigNode& node, const PlantFile& plant) {
  RandomConfig config;
  static_cast<StepPatternConfig&>(config) = ReadStepPattern(node, plant);
  config.setpoint_amplitude = node["setpoint_amplitude"].AsVector(plant.num_outputs());
  if ((config.setpoint_amplitude.array() < 0.0).any())
    node["setpoint_amplitude"].Fail("must be ≥ 0");
  return config;
}

}  // namespace

int PlantScenario::SamplesIn(double duration) const {
  return std::max(1, static_cast<int>(std::lround(duration / plant.sample_time)));
}

PlantScenario LoadPlantScenario(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  // The whole file, the controller's sections too: every process that reads a scenario
  // refuses the same misspelled key with the same message.
  CheckKnownKeys(root.yaml(), ScenarioSchema(), path);
  PlantScenario scenario;
  scenario.path = path;
  scenario.plant = LoadPlantFile(root["plant"].AsPath());
  if (root.Has("experiments")) {
    const ConfigNode experiments = root["experiments"];
    scenario.training = ReadStepPattern(experiments["training"], scenario.plant);
    if (scenario.SamplesIn(scenario.training.cycle_duration) < scenario.training.steps) {
      experiments["training"]["steps"].Fail("more steps than samples in a cycle");
    }
    scenario.generalization_seed = experiments["generalization"]["seed"].AsSeed();
    if (experiments.Has("random")) {
      scenario.random = ReadRandom(experiments["random"], scenario.plant);
    }
  }
  return scenario;
}

}  // namespace neurodmc::config
