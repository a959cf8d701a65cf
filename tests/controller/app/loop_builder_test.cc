#include "controller/app/loop_builder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "controller/app/controller_checkpoint.h"
#include "learner/weight_file.h"
#include "tests/controller/app/app_test_support.h"
#include "tests/support/eigen_vectors.h"
#include "tests/support/log_capture.h"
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

// The loops of one scenario start from one parse and build of it (a prototype, copied):
// each is still its own. A loop that has learned for a while leaves the next one built as
// the scenario's controller, answering sample 0 exactly as the first loop did.
TEST(LoopBuilderTest, LoopsOfOneScenarioShareItsBuildButNotTheirState) {
  LoopBuilder builder({});
  auto first = builder.Build({"a", Scenario("wood_berry")});
  const config::Scenario scenario = config::LoadScenario(Scenario("wood_berry"));
  const OperatingPoint& point = scenario.operating_point;
  const LoopReport first_answer = AnswerAtTheOperatingPoint(*first, point);
  LoopReport report;
  for (std::uint64_t k = 1; k < 20; ++k) {
    (void)first->OnDisturbance(k, point.disturbances, 0.0, &report);
    ASSERT_TRUE(first->OnMeasurement(k, 0.0, point.outputs + Eigen::Vector2d(0.3, -0.2),
                                     kNoReadback, 0.0, &report));
  }
  auto second = builder.Build({"b", Scenario("wood_berry")});
  EXPECT_EQ(second->loop_id(), "b");
  const LoopReport second_answer = AnswerAtTheOperatingPoint(*second, point);
  EXPECT_EQ(second_answer.u, first_answer.u);
  EXPECT_EQ(second_answer.u_network, first_answer.u_network);
  EXPECT_NE(report.u, first_answer.u) << "the first loop did move on";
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

// --checkpoint alone: fresh (and said so) while there is no checkpoint, then resumed from
// it: the weights and the memory come back, and the restarted loop goes on after its last
// sample. --weights takes a checkpoint's weights alone.
TEST(LoopBuilderTest, ACheckpointIsResumedFromWhenItExistsAndStartsFreshWhenNot) {
  const std::string folder = testing::TestFolder("loop-builder-resume");
  const config::Scenario scenario = config::LoadScenario(Scenario("wood_berry"));
  const OperatingPoint& point = scenario.operating_point;
  LoopOptions options;
  options.checkpoint = folder + "/{loop}.txt";
  const std::string file = folder + "/a.txt";
  std::vector<double> answer_to_3;
  {
    testing::LogCapture log;
    auto loop = LoopBuilder(options).Build({"a", Scenario("wood_berry")});
    EXPECT_TRUE(log.Contains("no checkpoint " + file + " yet: starting fresh")) << log.text();
    EXPECT_TRUE(std::filesystem::exists(file)) << "the first checkpoint, at start";
    LoopReport report;
    for (std::uint64_t k = 0; k < 3; ++k) {
      (void)loop->OnDisturbance(k, point.disturbances, 0.0, &report);
      ASSERT_TRUE(loop->OnMeasurement(k, 3.0 * static_cast<double>(k),
                                      point.outputs + Eigen::Vector2d(0.1, -0.1), kNoReadback, 0.0,
                                      &report));
    }
    loop->SaveAtExit();
    // What the first loop answers to sample 3, for the resumed one to equal.
    (void)loop->OnDisturbance(3, point.disturbances, 0.0, &report);
    ASSERT_TRUE(loop->OnMeasurement(3, 9.0, point.outputs + Eigen::Vector2d(0.1, -0.1), kNoReadback,
                                    0.0, &report));
    answer_to_3 = report.u;
  }
  const Checkpoint saved = LoadCheckpoint(file);
  ASSERT_TRUE(saved.memory && saved.memory->last_used);
  EXPECT_EQ(*saved.memory->last_used, 2u);

  testing::LogCapture log;
  auto resumed = LoopBuilder(options).Build({"a", Scenario("wood_berry")});
  EXPECT_TRUE(log.Contains("resumed from " + file + " after sample 2 (3 samples used"))
      << log.text();
  LoopReport report;
  EXPECT_FALSE(resumed->OnMeasurement(1, 3.0, point.outputs, kNoReadback, 0.0, &report))
      << "an old sample is stale";
  (void)resumed->OnDisturbance(3, point.disturbances, 0.0, &report);
  ASSERT_TRUE(resumed->OnMeasurement(3, 9.0, point.outputs + Eigen::Vector2d(0.1, -0.1),
                                     kNoReadback, 0.0, &report));
  EXPECT_TRUE(report.accepted);
  EXPECT_EQ(report.u, answer_to_3);
  EXPECT_EQ(report.counters.samples, 4u);

  LoopOptions from_weights;
  from_weights.weights = file;
  from_weights.checkpoint = folder + "/fresh.txt";
  auto fresh = LoopBuilder(from_weights).Build({"a", Scenario("wood_berry")});
  EXPECT_EQ(LoadCheckpoint(folder + "/fresh.txt").network.weights(), saved.network.weights());
  EXPECT_FALSE(LoadCheckpoint(folder + "/fresh.txt").memory->last_used) << "the DMC fresh";
}

// A checkpoint of another loop, or of another scenario's sizes, stops the controller (exit
// 2); a malformed one is a run-time error (exit 1) and is not overwritten.
TEST(LoopBuilderTest, ACheckpointOfAnotherLoopOrOtherSizesIsAConfigError) {
  const std::string folder = testing::TestFolder("loop-builder-misfit");
  LoopOptions options;
  options.checkpoint = folder + "/{loop}.txt";
  LoopBuilder(options).Build({"a", Scenario("wood_berry")});
  std::filesystem::copy_file(folder + "/a.txt", folder + "/b.txt");
  try {
    LoopBuilder(options).Build({"b", Scenario("wood_berry")});
    FAIL() << "a checkpoint of loop a resumed loop b";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("the checkpoint is of loop 'a', not 'b'"),
              std::string::npos)
        << e.what();
  }
  const Checkpoint a = LoadCheckpoint(folder + "/a.txt");
  NodeMemory longer = *a.memory;
  longer.dmc.free_response = Eigen::VectorXd::Zero(longer.dmc.free_response.size() + 2);
  SaveCheckpoint(folder + "/c.txt", a.network, longer, "c");
  try {
    LoopBuilder(options).Build({"c", Scenario("wood_berry")});
    FAIL() << "a memory of other sizes was restored";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("does not fit the scenario: the checkpoint's DMC free "
                                         "response has"),
              std::string::npos)
        << e.what();
  }
  const std::string garbled = "neurodmc-weights 2\nlayer_sizes 4 10 2\n";
  { std::ofstream(folder + "/d.txt") << garbled; }
  try {
    LoopBuilder(options).Build({"d", Scenario("wood_berry")});
    FAIL() << "a malformed checkpoint was taken";
  } catch (const config::ConfigError& e) {
    FAIL() << "a malformed file is not a configuration error: " << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(folder + "/d.txt"), std::string::npos) << e.what();
  }
  std::ifstream in(folder + "/d.txt");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), garbled) << "overwritten";
}

TEST(LoopBuilderTest, ABadScenarioIsAConfigError) {
  LoopBuilder builder({});
  EXPECT_THROW(builder.Build({"a", Scenario("no_such_scenario")}), config::ConfigError);
}

}  // namespace
}  // namespace neurodmc::controller
