// The learner's defaults from the model (learner/LEARNING.md) on Wood-Berry: what they
// resolve to, that a hand-set value wins, that they carry over to other plant units, and
// that learning on them does not drift.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/config_error.h"
#include "tools/experiment/experiments.h"

namespace neurodmc::experiment {
namespace {

const std::string kSource = std::string(NEURODMC_SOURCE_DIR) + "/";

// tools/scenarios/wood_berry.yaml with `learner: {}` (every default), written next to a
// copy of its plant file whose MV gains are multiplied by @p mv_gain, with Λ × mv_gain so
// that the DMC moves exactly 1 / mv_gain as much. Without experiments when asked.
std::string WriteWoodBerry(const std::string& name, double mv_gain, bool experiments = true) {
  const std::string folder = ::testing::TempDir() + "learner_defaults/" + name + "/";
  std::filesystem::create_directories(folder);
  YAML::Node plant = YAML::LoadFile(kSource + "plant/models/wood_berry_paper.yaml");
  for (std::size_t i = 0; i < plant["transfer_functions"].size(); ++i) {
    for (std::size_t j = 0; j < 2; ++j) {
      YAML::Node element = plant["transfer_functions"][i][j];
      element[0] = element[0].as<double>() * mv_gain;
    }
  }
  std::ofstream(folder + "plant.yaml") << plant;
  YAML::Node scenario = YAML::LoadFile(kSource + "tools/scenarios/wood_berry.yaml");
  scenario["plant"] = "plant.yaml";
  scenario["model"]["file"] = "plant.yaml";
  scenario["learner"] = YAML::Node(YAML::NodeType::Map);
  for (std::size_t j = 0; j < 2; ++j) {
    scenario["dmc"]["move_suppression"][j] =
        scenario["dmc"]["move_suppression"][j].as<double>() * mv_gain;
  }
  if (experiments) {
    scenario["experiments"]["mismatch"].reset();
    scenario["experiments"].remove("mismatch");
  } else {
    scenario.remove("experiments");
  }
  std::ofstream(folder + "scenario.yaml") << scenario;
  return folder + "scenario.yaml";
}

ExperimentContext Context(const config::Scenario& scenario, const std::string& name) {
  ExperimentContext context;
  context.scenario = &scenario;
  context.folder = ::testing::TempDir() + "learner_defaults/run_" + name;
  context.plots = false;
  return context;
}

std::vector<double> IsePerCycle(const nlohmann::json& summary) {
  std::vector<double> ise;
  for (const auto& cycle : summary["ise_per_cycle"]) {
    double total = 0.0;
    for (double v : cycle) total += v;
    ise.push_back(total);
  }
  return ise;
}

// The largest cycle after the best, over the best.
double DriftOf(const std::vector<double>& ise) {
  const auto best = std::min_element(ise.begin(), ise.end());
  return *std::max_element(best, ise.end()) / *best;
}

TEST(LearnerDefaultsTest, AnEmptyLearnerSectionResolvesFromTheModel) {
  const config::Scenario s = config::LoadScenario(WriteWoodBerry("resolve", 1.0));
  const config::ResolvedLearner r = config::ResolveLearner(s, config::BuildModel(s));
  EXPECT_EQ(r.update, learner::LearnerUpdate::kFiltered);
  EXPECT_EQ(r.learning_rate, config::DefaultLearningRate(learner::LearnerUpdate::kFiltered));
  EXPECT_EQ(r.output_scale_from, "model");
  // 2 × |−G(0)⁻¹ G_d(0)| × 0.5 lb/min (learner/LEARNING.md).
  EXPECT_NEAR(r.output_scale(0), 0.135, 1e-3);
  EXPECT_NEAR(r.output_scale(1), 0.292, 1e-3);
  EXPECT_EQ(r.disturbance_scale(0), 0.5);
  EXPECT_EQ(r.delays_from, "model");
  // 0..20: the feed reaches x_D 2 samples after the reflux (8.1 against 1 min), + 3 τ (τ = 6).
  EXPECT_EQ(r.delays.size(), 21u);
  EXPECT_GT(r.effect_samples, 10);
  const std::string text = config::DescribeLearner(r);
  EXPECT_NE(text.find("output_scale 0.135"), std::string::npos) << text;
  EXPECT_NE(text.find("(model"), std::string::npos) << text;
}

TEST(LearnerDefaultsTest, AHandSetValueWins) {
  config::Scenario s = config::LoadScenario(WriteWoodBerry("hand", 1.0));
  s.learner.output_scale = Eigen::Vector2d(0.3, 0.4);
  s.learner.delays = {0, 1, 2, 3};
  s.learner.learning_rate = 0.05;
  const config::ResolvedLearner r = config::ResolveLearner(s, config::BuildModel(s));
  EXPECT_EQ(r.output_scale, Eigen::Vector2d(0.3, 0.4));
  EXPECT_EQ(r.output_scale_from, "scenario");
  EXPECT_EQ(r.delays, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(r.learning_rate, 0.05);
  EXPECT_EQ(r.learning_rate_from, "scenario");
}

TEST(LearnerDefaultsTest, WithoutADisturbanceRangeTheScalesCannotComeFromTheModel) {
  try {
    config::LoadScenario(WriteWoodBerry("norange", 1.0, false));
    FAIL() << "loaded";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("learner.disturbance_range"), std::string::npos)
        << e.what();
  }
}

// One default η serves any plant units: MV gains × 100 (and Λ × 100, so that the DMC is the
// same controller) give the same CVs, hence the same ISE, cycle by cycle.
TEST(LearnerDefaultsTest, LearningIsTheSameInAnyMvUnits) {
  std::vector<std::vector<double>> runs;
  for (double gain : {1.0, 100.0}) {
    config::Scenario s = config::LoadScenario(WriteWoodBerry("gain" + std::to_string(gain), gain));
    s.training.cycles = 8;
    runs.push_back(IsePerCycle(RunTraining(Context(s, "gain")).summary));
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (std::size_t c = 0; c < runs[0].size(); ++c) {
    EXPECT_NEAR(runs[1][c], runs[0][c], 1e-6 * runs[0][c]) << "cycle " << c + 1;
  }
  EXPECT_LT(runs[0].back(), 0.5 * runs[0].front());  // it learned
}

// Issue 11's drift goal: 150 cycles on the defaults, no cycle after the best above 1.3 × the
// best. The paper's update with its hand scales, which the defaults replace, does drift
// (so this test can fail).
TEST(LearnerDefaultsTest, ADefaultNetworkDoesNotDriftOver150Cycles) {
  config::Scenario s = config::LoadScenario(WriteWoodBerry("drift", 1.0));
  s.training.cycles = 150;
  const nlohmann::json summary = RunTraining(Context(s, "drift")).summary;
  const std::vector<double> defaults = IsePerCycle(summary);
  EXPECT_LE(DriftOf(defaults), 1.3);
  double dmc_alone = 0.0;
  for (double v : summary["dmc_alone_ise"]) dmc_alone += v;
  EXPECT_LT(defaults.back(), 0.1 * dmc_alone);

  s.learner.update = learner::LearnerUpdate::kPaper;
  s.learner.learning_rate = 0.01;
  s.learner.output_scale = Eigen::Vector2d(0.3, 0.3);
  s.learner.delays = {0, 1, 2, 3};
  s.learner.differences = false;
  s.learner.supervisor.tracking_best_factor = 0.0;
  const std::vector<double> paper = IsePerCycle(RunTraining(Context(s, "drift_paper")).summary);
  EXPECT_GT(DriftOf(paper), 2.0);
}

// The window from the model (lead + 3 τ) brings the network within 3 × feedforward DMC on the
// unseen pattern (2.7 ×, learner/LEARNING.md); the paper's four delays stay 8.5 × away.
TEST(LearnerDefaultsTest, TheModelsWindowComesWithin3TimesFeedforwardDmc) {
  config::Scenario s = config::LoadScenario(WriteWoodBerry("window", 1.0));
  const auto total = [](const nlohmann::json& v) {
    double t = 0.0;
    for (double x : v) t += x;
    return t;
  };
  const nlohmann::json chosen = RunGeneralization(Context(s, "window")).summary;
  s.learner.delays = {0, 1, 2, 3};
  const nlohmann::json paper = RunGeneralization(Context(s, "window_paper")).summary;
  EXPECT_LT(total(chosen["nn_ise"]), total(paper["nn_ise"]));
  EXPECT_LT(total(chosen["ffdmc_ise"]), total(chosen["nn_ise"]));
  EXPECT_LE(total(chosen["nn_ise"]), 3.0 * total(chosen["ffdmc_ise"]));
  EXPECT_GT(total(paper["nn_ise"]), 3.0 * total(paper["ffdmc_ise"]));
  EXPECT_LT(total(chosen["nn_ise"]), 0.1 * total(chosen["dmc_alone_ise"]));
}

}  // namespace
}  // namespace neurodmc::experiment
