#include "controller/app/loop_builder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "learner/weight_file.h"
#include "tests/controller/app/app_test_support.h"
#include "tests/support/eigen_vectors.h"
#include "tools/config/config_node.h"
#include "tools/config/scenario.h"

namespace neurodmc::controller {
namespace {

std::string Scenario(const std::string& name) {
  return std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/" + name + ".yaml";
}

using neurodmc::testing::kNoReadback;
using neurodmc::testing::ToVector;

// Sample 0 at the scenario's operating point, answered by @p loop.
LoopReport AnswerAtTheOperatingPoint(LoopInstance& loop, const OperatingPoint& point) {
  LoopReport report;
  (void)loop.OnDisturbance(0, point.disturbances, 0.0, &report);
  EXPECT_TRUE(loop.OnMeasurement(0, 0.0, point.outputs + Eigen::Vector2d(0.1, -0.1), kNoReadback,
                                 0.0, &report));
  return report;
}

TEST(LoopBuilderTest, ATriggeredLoopIsTheScenariosControllerAtItsOperatingPoint) {
  LoopBuilder builder({});
  auto loop = builder.Build({"a", Scenario("wood_berry")});
  EXPECT_EQ(loop->loop_id(), "a");
  EXPECT_EQ(builder.period_s(), 0.0);

  const config::Scenario scenario = config::LoadScenario(Scenario("wood_berry"));
  ControllerNode twin(config::BuildController(scenario, config::BuildModel(scenario),
                                              config::ControllerKind::kNeuralDmc),
                      true, scenario.operating_point);
  const OperatingPoint& point = scenario.operating_point;
  twin.OnDisturbance(0, point.disturbances);
  const auto expected = twin.OnMeasurement(0, 0.0, point.outputs + Eigen::Vector2d(0.1, -0.1));
  const LoopReport report = AnswerAtTheOperatingPoint(*loop, point);
  EXPECT_TRUE(report.accepted);
  EXPECT_TRUE(report.learning);
  EXPECT_EQ(report.u, ToVector(*expected->u));
  EXPECT_GT(std::abs(report.u[0] - point.inputs[0]), 1e-9) << "the comparison is not at rest";
}

TEST(LoopBuilderTest, KindAndLearningComeFromTheOptions) {
  LoopOptions options;
  options.kind = "dmc";
  options.no_learning = true;
  LoopBuilder builder(options);
  auto loop = builder.Build({"a", Scenario("wood_berry")});
  const config::Scenario scenario = config::LoadScenario(Scenario("wood_berry"));
  const LoopReport report = AnswerAtTheOperatingPoint(*loop, scenario.operating_point);
  EXPECT_FALSE(report.learning);
  EXPECT_EQ(report.u_network, (std::vector<double>{0.0, 0.0})) << "plain DMC has no network";
}

TEST(LoopBuilderTest, TheClockedPeriodIsThePlantsSampleTimeOverTheTimeScale) {
  LoopOptions options;
  options.clocked = true;
  options.time_scale = 60.0;  // Wood-Berry samples every 3 min: 3 s of wall clock
  LoopBuilder builder(options);
  auto loop = builder.Build({"a", Scenario("wood_berry")});
  EXPECT_DOUBLE_EQ(builder.period_s(), 3.0);
  LoopReport report;
  EXPECT_FALSE(loop->OnMeasurement(0, 0.0, Eigen::Vector2d(96.0, 0.5), kNoReadback, 0.0, &report))
      << "a clocked loop only keeps the sample";
  EXPECT_TRUE(loop->Tick(0.1, &report));
  EXPECT_NO_THROW(builder.Build({"b", Scenario("wood_berry")}));  // the same period

  options.period = 0.25;
  LoopBuilder fixed(options);
  fixed.Build({"a", Scenario("wood_berry")});
  EXPECT_DOUBLE_EQ(fixed.period_s(), 0.25);
}

TEST(LoopBuilderTest, ClockedLoopsOfOneProcessShareOnePeriod) {
  LoopOptions options;
  options.clocked = true;
  LoopBuilder builder(options);
  builder.Build({"a", Scenario("wood_berry")});                  // 3 min
  EXPECT_THROW(builder.Build({"b", Scenario("williams_otto")}),  // 1 min
               config::ConfigError);
}

TEST(LoopBuilderTest, EachLoopLoadsItsOwnWeightsWhichMustFitTheNetwork) {
  const std::string folder = testing::TestFolder("loop-builder-weights");
  learner::Mlp trained({4, 10, 2});
  trained.InitializeRandom(5, 0.2);
  learner::SaveWeights(trained, folder + "/a.txt");
  learner::SaveWeights(learner::Mlp({4, 5, 2}), folder + "/b.txt");
  LoopOptions options;
  options.weights = folder + "/{loop}.txt";
  options.checkpoint = folder + "/{loop}_checkpoint.txt";
  LoopBuilder builder(options);
  auto loop = builder.Build({"a", Scenario("wood_berry")});
  loop->OnCommand({1, LoopCommand::Kind::kSaveWeights, folder + "/a_now.txt"});
  EXPECT_EQ(learner::LoadWeights(folder + "/a_now.txt").weights(), trained.weights());
  loop->SaveAtExit();
  EXPECT_TRUE(std::filesystem::exists(folder + "/a_checkpoint.txt"));
  EXPECT_THROW(builder.Build({"b", Scenario("wood_berry")}), config::ConfigError);
}

TEST(LoopBuilderTest, ABadScenarioIsAConfigError) {
  LoopBuilder builder({});
  EXPECT_THROW(builder.Build({"a", Scenario("no_such_scenario")}), config::ConfigError);
}

}  // namespace
}  // namespace neurodmc::controller
