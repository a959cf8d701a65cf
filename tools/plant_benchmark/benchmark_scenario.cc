#include "tools/plant_benchmark/benchmark_scenario.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace neurodmc::plant_benchmark {

namespace {

std::string ScenarioNumber(double value, int digits = 17) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return text;
}

std::string YamlList(int count, const std::string& value) {
  std::string list = "[";
  for (int i = 0; i < count; ++i) list += (i ? ", " : "") + value;
  return list + "]";
}

}  // namespace

BenchmarkSettings ChooseSettings(const RandomPlant& plant, int cycles) {
  BenchmarkSettings s;
  s.model_horizon = static_cast<int>(std::ceil(SlowestSettling(plant, 14.0)));
  s.prediction_horizon =
      std::clamp(static_cast<int>(std::ceil(SlowestSettling(plant, 3.0))), 10, 40);
  s.model_horizon = std::max(s.model_horizon, s.prediction_horizon);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(plant.steady_gain);
  s.move_suppression = 0.01 * svd.singularValues().minCoeff();
  double slowest_mv_dead_time = 0.0;
  for (int i = 0; i < plant.size; ++i) {
    for (int j = 0; j < plant.size; ++j) {
      slowest_mv_dead_time =
          std::max(slowest_mv_dead_time, plant.transfer_functions.at(i, j).dead_time);
    }
  }
  s.step_samples = static_cast<int>(
      std::ceil(SlowestSettling(plant, 5.0) + slowest_mv_dead_time / plant.sample_time));
  // Two more draws of their own, so that the patterns are a function of the plant's seed.
  s.training_seed = PlantSeed(plant.seed, 1) >> 32;
  s.generalization_seed = PlantSeed(plant.seed, 2) >> 32;
  if (s.generalization_seed == s.training_seed) ++s.generalization_seed;
  s.cycles = cycles;
  return s;
}

std::string HandLearnerYaml(const RandomPlant& plant, const BenchmarkSettings& settings) {
  // The steady feedforward: u = −G(0)⁻¹ G_d(0) d, at most Σ_k |M_jk| a on MV j.
  const Eigen::MatrixXd feedforward =
      plant.steady_gain.partialPivLu().solve(plant.disturbance_steady_gain);
  const Eigen::VectorXd largest =
      feedforward.cwiseAbs().rowwise().sum() * settings.disturbance_amplitude;
  std::string output_scale = "[";
  for (Eigen::Index j = 0; j < largest.size(); ++j) {
    output_scale += (j ? ", " : "") + ScenarioNumber(2.0 * largest(j), 6);
  }
  output_scale += "]";
  std::ostringstream out;
  out << "{hidden_layers: [10], bias: false, initial_weight_scale: 0.01, seed: 1, "
      << "learning_rate: 0.01, output_scale: " << output_scale << ", delays: [0, 1, 2, 3], "
      << "disturbance_scale: "
      << YamlList(plant.num_disturbances, ScenarioNumber(settings.disturbance_amplitude)) << "}";
  return out.str();
}

std::string LearnerYaml(const RandomPlant& plant, const BenchmarkSettings& settings,
                        const LearnerSection& section) {
  YAML::Node merged(YAML::NodeType::Map);
  if (section.hand_scales) merged = YAML::Load(HandLearnerYaml(plant, settings));
  if (!section.extra_yaml.empty()) {
    YAML::Node extra;
    try {
      extra = YAML::Load(section.extra_yaml);
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument("the learner keys '" + section.extra_yaml +
                                  "' are not YAML: " + e.what());
    }
    if (!extra.IsMap()) {
      throw std::invalid_argument("the learner keys '" + section.extra_yaml +
                                  "' are not a YAML map (e.g. '{learning_rate: 0.02}')");
    }
    for (const auto& entry : extra) merged[entry.first.as<std::string>()] = entry.second;
  }
  YAML::Emitter out;
  out << YAML::Flow << merged;
  return out.c_str();
}

std::string ScenarioYaml(const RandomPlant& plant, const BenchmarkSettings& s,
                         const std::string& learner_yaml, const std::string& plant_file) {
  const int n = plant.size;
  std::ostringstream out;
  out << "# A random plant of neurodmc-plant-benchmark (tools/plant_benchmark), seed " << plant.seed
      << ":\n# " << n << " x " << n << ", " << plant.num_disturbances
      << " measured disturbance(s), cond(G(0)) = " << ScenarioNumber(plant.condition, 4)
      << ". Tuned by the rule of tools/plant_benchmark/README.md.\n"
      << "plant: " << plant_file << "\n\n"
      << "model:\n  source: transfer_functions\n  file: " << plant_file
      << "\n  horizon: " << s.model_horizon << "          # the slowest θ + 14 τ\n\n"
      << "dmc:\n  prediction_horizon: " << s.prediction_horizon
      << "   # the slowest θ + 3 τ, in [10, 40]\n  control_horizon: " << s.control_horizon
      << "\n  output_weights: " << YamlList(n, "1")
      << "\n  move_suppression: " << YamlList(n, ScenarioNumber(s.move_suppression))
      << "   # 0.01 σ_min(G(0))\n\n"
      << "learner: " << learner_yaml << "\n\n"
      << "experiments:\n  training:\n    cycle_duration: "
      << ScenarioNumber(s.steps * s.step_samples * plant.sample_time) << "   # " << s.steps
      << " steps of " << s.step_samples << " samples\n    steps: " << s.steps
      << "\n    disturbance_amplitude: "
      << YamlList(plant.num_disturbances, ScenarioNumber(s.disturbance_amplitude))
      << "\n    seed: " << s.training_seed << "\n    cycles: " << s.cycles
      << "\n  generalization:   # the unseen pattern\n    seed: " << s.generalization_seed << "\n";
  return out.str();
}

}  // namespace neurodmc::plant_benchmark
