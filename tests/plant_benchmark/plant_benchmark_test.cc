#include "tools/plant_benchmark/plant_benchmark.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "controller/dmc.h"
#include "plant/signal_pattern.h"
#include "tools/config/scenario.h"
#include "tools/experiment/experiments.h"
#include "tools/plant_benchmark/benchmark_report.h"

namespace neurodmc::plant_benchmark {
namespace {

BenchmarkOptions Subset(const std::string& name, int plants, int cycles, bool hand_scales) {
  BenchmarkOptions options;
  options.plants = plants;
  options.cycles = cycles;
  options.seed = 1;
  options.out = ::testing::TempDir() + name;
  options.learner.hand_scales = hand_scales;
  return options;
}

// DMC alone from rest on the unseen pattern, written here from the core's parts (the DMC,
// not NeuralDmc; no ClosedLoop, no CycleAccumulator): the second method.
double IndependentDmcIse(const std::string& scenario_path) {
  const config::Scenario s = config::LoadScenario(scenario_path);
  controller::Dmc dmc(config::BuildModel(s), s.dmc);
  const auto plant = config::MakePlant(s.plant);
  const plant::SignalSchedule unseen =
      plant::MakeTrainingPattern({s.SamplesIn(s.training.cycle_duration), s.training.steps,
                                  s.training.disturbance_amplitude, s.generalization_seed},
                                 s.plant.num_outputs());
  controller::DmcMoves moves = dmc.MakeMoves();
  Eigen::VectorXd ise = Eigen::VectorXd::Zero(s.plant.num_outputs());
  for (int k = 0; k < unseen.num_samples(); ++k) {
    const Eigen::VectorXd y = plant->output();
    const Eigen::VectorXd d = unseen.disturbance.row(k).transpose();
    const Eigen::VectorXd r = unseen.setpoint.row(k).transpose();
    EXPECT_EQ(dmc.Step(y, d, r, &moves), controller::DmcStatus::kOk);
    ise += s.plant.sample_time * (r - y).cwiseAbs2();
    EXPECT_EQ(plant->Advance(moves.u_dmc, d), plant::AdvanceStatus::kOk);
  }
  return ise.sum();
}

TEST(PlantBenchmarkTest, DmcAloneIseEqualsAnIndependentClosedLoop) {
  BenchmarkOptions options = Subset("pb_independent", 4, 2, /*hand_scales=*/true);
  const BenchmarkRun run = RunBenchmark(options);
  ASSERT_EQ(run.plants.size(), 4u);
  for (const PlantResult& p : run.plants) {
    ASSERT_TRUE(p.ok()) << p.error;
    const double independent =
        IndependentDmcIse(PlantFolder(options.out, p.index) + "/scenario.yaml");
    EXPECT_NEAR(p.dmc_ise, independent, 1e-12 * independent) << "plant " << p.index;
    EXPECT_GT(p.dmc_ise, 0.0);
    EXPECT_EQ(p.training_ise.size(), 2u);
    EXPECT_NEAR(p.nn_ratio, p.nn_ise / p.dmc_ise, 1e-15);
    EXPECT_NEAR(p.ff_ratio, p.ff_ise / p.dmc_ise, 1e-15);
  }
}

// The benchmark measures as wb-generalize does: the same scenario through RunGeneralization
// gives the same DMC-alone and trained-network ISE.
TEST(PlantBenchmarkTest, MeasuresAsWbGeneralizeDoes) {
  BenchmarkOptions options = Subset("pb_generalize", 2, 3, /*hand_scales=*/true);
  const BenchmarkRun run = RunBenchmark(options);
  for (const PlantResult& p : run.plants) {
    ASSERT_TRUE(p.ok()) << p.error;
    const config::Scenario s =
        config::LoadScenario(PlantFolder(options.out, p.index) + "/scenario.yaml");
    experiment::ExperimentContext context;
    context.scenario = &s;
    context.folder = ::testing::TempDir() + "pb_generalize_experiment";
    context.plots = false;
    const experiment::ExperimentResult result = experiment::RunGeneralization(context);
    double dmc = 0.0, nn = 0.0;
    for (double v : result.summary["dmc_alone_ise"]) dmc += v;
    for (double v : result.summary["nn_ise"]) nn += v;
    EXPECT_NEAR(p.dmc_ise, dmc, 1e-12 * dmc) << "plant " << p.index;
    EXPECT_NEAR(p.nn_ise, nn, 1e-12 * nn) << "plant " << p.index;
  }
}

TEST(PlantBenchmarkTest, TheSameSeedGivesTheSameRunAndFiles) {
  const BenchmarkRun a = RunBenchmark(Subset("pb_same_a", 2, 2, true));
  const BenchmarkRun b = RunBenchmark(Subset("pb_same_b", 2, 2, true));
  ASSERT_EQ(a.plants.size(), b.plants.size());
  for (std::size_t i = 0; i < a.plants.size(); ++i) {
    EXPECT_EQ(a.plants[i].seed, b.plants[i].seed);
    EXPECT_EQ(a.plants[i].dmc_ise, b.plants[i].dmc_ise);
    EXPECT_EQ(a.plants[i].nn_ise, b.plants[i].nn_ise);
    EXPECT_EQ(a.plants[i].training_ise, b.plants[i].training_ise);
  }
  auto text = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string pa = PlantFolder(::testing::TempDir() + "pb_same_a", 1);
  const std::string pb = PlantFolder(::testing::TempDir() + "pb_same_b", 1);
  EXPECT_EQ(text(pa + "/plant.yaml"), text(pb + "/plant.yaml"));
  EXPECT_EQ(text(pa + "/scenario.yaml"), text(pb + "/scenario.yaml"));
}

// A plant whose scenario does not load is reported with the reason; the others still run.
TEST(PlantBenchmarkTest, APlantThatFailsIsReportedAndTheRunGoesOn) {
  BenchmarkOptions options = Subset("pb_failing", 2, 1, true);
  options.learner.extra_yaml = "{hidden_layers: [0]}";
  const BenchmarkRun run = RunBenchmark(options);
  ASSERT_EQ(run.plants.size(), 2u);
  for (const PlantResult& p : run.plants) {
    EXPECT_FALSE(p.ok());
    EXPECT_NE(p.error.find("learner.hidden_layers"), std::string::npos) << p.error;
  }
  EXPECT_EQ(run.summary.failed, 2);
  EXPECT_FALSE(run.summary.goal_met);
  WriteReport(run, {&options, "test", false}, options.out);
  std::ifstream table(options.out + "/table.md");
  const std::string text(std::istreambuf_iterator<char>(table), {});
  EXPECT_NE(text.find("**failed**"), std::string::npos);
  const nlohmann::json summary =
      nlohmann::json::parse(std::ifstream(options.out + "/summary.json"));
  EXPECT_EQ(summary["failed"], 2);
  EXPECT_TRUE(summary["results"][0].contains("error"));
}

// A draw that DMC alone does not control is drawn again, and its files are kept aside.
TEST(PlantBenchmarkTest, ADrawDmcAloneDoesNotControlIsDrawnAgain) {
  // Plant 4 of seed 1 has a slow right-half-plane zero (≈ 0.017 rad/min): DMC alone by the
  // rule diverges on it.
  BenchmarkOptions options = Subset("pb_redraw", 5, 1, true);
  options.only = {4};
  const BenchmarkRun run = RunBenchmark(options);
  ASSERT_EQ(run.plants.size(), 1u);
  const PlantResult& p = run.plants[0];
  ASSERT_TRUE(p.ok()) << p.error;
  ASSERT_EQ(p.rejected.size(), 1u);
  EXPECT_GT(p.rejected[0].dmc_over_uncontrolled, 1.0);
  EXPECT_EQ(p.seed, DrawSeed(1, 4, 1));
  EXPECT_LE(p.dmc_over_uncontrolled(), options.max_dmc_over_uncontrolled);
  EXPECT_TRUE(std::filesystem::exists(PlantFolder(options.out, 4) + "/rejected-0/plant.yaml"));
  EXPECT_EQ(run.summary.rejected_draws, 1);
}

TEST(PlantBenchmarkTest, SummaryCountsAgainstTheGoal) {
  std::vector<PlantResult> plants(10);
  for (int i = 0; i < 10; ++i) {
    plants[static_cast<std::size_t>(i)].nn_ratio = 0.1 * (i + 1);  // 0.1 … 1.0
    plants[static_cast<std::size_t>(i)].ff_ratio = 0.05;
  }
  BenchmarkSummary s = Summarize(plants, {});
  EXPECT_DOUBLE_EQ(s.fraction_reaching_ratio, 0.5);
  EXPECT_EQ(s.worse_than_dmc, 0);
  EXPECT_DOUBLE_EQ(s.worst_nn_ratio, 1.0);
  EXPECT_NEAR(s.median_nn_ratio, 0.55, 1e-15);
  EXPECT_FALSE(s.goal_met);
  EXPECT_TRUE(Summarize(plants, {1.0, 0.9}).goal_met);
  plants[9].nn_ratio = 1.01;
  EXPECT_FALSE(Summarize(plants, {1.1, 0.9}).goal_met);  // one worse than DMC alone
  EXPECT_EQ(Summarize(plants, {1.1, 0.9}).worse_than_dmc, 1);
  plants[9].error = "did not load";
  s = Summarize(plants, {1.1, 0.9});
  EXPECT_EQ(s.failed, 1);
  EXPECT_DOUBLE_EQ(s.fraction_reaching_ratio, 0.9);  // a failed plant counts against
  EXPECT_FALSE(s.goal_met);
}

}  // namespace
}  // namespace neurodmc::plant_benchmark
