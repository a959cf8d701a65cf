#include "tools/steptest/step_test_setup.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/support/column_scenario.h"
#include "tools/config/config_node.h"

namespace neurodmc::steptest {
namespace {

// Two MVs at 1.95 and 1.71, two CVs, one disturbance; a model horizon of 20.
config::Scenario Column() {
  auto scenario = neurodmc::testing::ColumnScenario<config::Scenario>();
  scenario.model.horizon = 20;
  return scenario;
}

StepTestRequest Steps(std::vector<double> step) {
  StepTestRequest request;
  request.step = std::move(step);
  return request;
}

// The ConfigError's message, or "" if none was thrown.
std::string ErrorOf(const StepTestRequest& request, const config::Scenario& scenario = Column()) {
  try {
    MakeStepTestSetup(request, scenario);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(StepTestSetupTest, DefaultsComeFromThePlantAndTheModelHorizon) {
  const StepTestSetup setup = MakeStepTestSetup(Steps({0.1, -0.2}), Column());
  EXPECT_EQ(setup.plan.step, Eigen::Vector2d(0.1, -0.2));
  EXPECT_EQ(setup.plan.base, Eigen::Vector2d(1.95, 1.71));
  EXPECT_EQ(setup.plan.hold, 20);
  EXPECT_EQ(setup.plan.settle, 20);
  EXPECT_EQ(setup.plan.repeats, 1);
  EXPECT_FALSE(setup.plan.both_directions);
  EXPECT_EQ(setup.identification.horizon, 20);
  EXPECT_EQ(setup.identification.smoothing, 0.0);
  EXPECT_FALSE(setup.identification.identify_disturbances);
}

TEST(StepTestSetupTest, GivenValuesWin) {
  StepTestRequest request = Steps({0.1, 0.1});
  request.base = {2.0, 1.5};
  request.horizon = 10;
  request.hold = 12;
  request.repeats = 3;
  request.settle = 0;
  request.both_directions = true;
  request.identify_disturbance = true;
  request.smoothing = "0.25";
  const StepTestSetup setup = MakeStepTestSetup(request, Column());
  EXPECT_EQ(setup.plan.base, Eigen::Vector2d(2.0, 1.5));
  EXPECT_EQ(setup.plan.hold, 12);
  EXPECT_EQ(setup.plan.repeats, 3);
  EXPECT_EQ(setup.plan.settle, 0);
  EXPECT_TRUE(setup.plan.both_directions);
  EXPECT_EQ(setup.identification.horizon, 10);
  EXPECT_TRUE(setup.identification.identify_disturbances);
  EXPECT_EQ(setup.identification.smoothing, 0.25);
  request.smoothing = "auto";
  EXPECT_EQ(MakeStepTestSetup(request, Column()).identification.smoothing, -1.0);
}

TEST(StepTestSetupTest, TheScenariosPerturbationStepsAreTheDefaultSteps) {
  config::Scenario scenario = Column();
  scenario.model.source = config::ModelSpec::Source::kStepTest;
  scenario.model.step = Eigen::Vector3d(0.05, 0.07, 0.3);  // per MV, then the disturbance
  EXPECT_EQ(MakeStepTestSetup({}, scenario).plan.step, Eigen::Vector2d(0.05, 0.07));
  EXPECT_NE(ErrorOf({}), "");  // a transfer-function model gives none
}

TEST(StepTestSetupTest, EachBadSettingNamesItsOptionAndTheReason) {
  EXPECT_EQ(ErrorOf({}), "command line: key '--step': give one step per MV (2, in the MVs' units)");
  EXPECT_EQ(ErrorOf(Steps({0.1, 0.1, 0.1})),
            "command line: key '--step': need one step per MV (2), got 3");
  StepTestRequest request = Steps({0.1, 0.1});
  request.base = {1.0};
  EXPECT_EQ(ErrorOf(request), "command line: key '--base': need one value per MV (2), got 1");
  config::Scenario no_horizon = Column();
  no_horizon.model.horizon = 0;
  EXPECT_EQ(ErrorOf(Steps({0.1, 0.1}), no_horizon),
            "command line: key '--horizon': the scenario gives no model horizon: set one");
  for (const std::string bad : {"", "fast", "-1", "0.5x", "nan"}) {
    request = Steps({0.1, 0.1});
    request.smoothing = bad;
    EXPECT_EQ(ErrorOf(request),
              "command line: key '--smoothing': expected auto, none or a "
              "weight ≥ 0, got '" +
                  bad + "'");
  }
  config::Scenario no_disturbance = Column();
  no_disturbance.plant.disturbances.clear();
  request = Steps({0.1, 0.1});
  request.identify_disturbance = true;
  EXPECT_EQ(ErrorOf(request, no_disturbance),
            "command line: key '--identify-disturbance': the plant has no disturbance");
}

TEST(StepTestSetupTest, APlanThatCannotDetermineTheModelFailsBeforeAnyDds) {
  StepTestRequest zero = Steps({0.1, 0.0});
  EXPECT_NE(ErrorOf(zero).find("command line: "), std::string::npos) << ErrorOf(zero);
  StepTestRequest short_plan = Steps({0.1, 0.1});
  short_plan.hold = 1;
  short_plan.settle = 0;  // 4 samples for 20 coefficients
  const std::string error = ErrorOf(short_plan);
  EXPECT_EQ(error.rfind("command line: ", 0), 0u) << error;
  EXPECT_GT(error.size(), std::string("command line: ").size()) << error;
}

TEST(StepTestSetupTest, NamesAndSteadyStatesOfTheSignals) {
  const config::Scenario scenario = Column();
  EXPECT_EQ(SignalNames(scenario.plant.outputs), (std::vector<std::string>{"x_d", "x_b"}));
  EXPECT_EQ(SignalNames({}), std::vector<std::string>{});
  EXPECT_EQ(config::SteadyStateOf(scenario.plant.inputs), Eigen::Vector2d(1.95, 1.71));
  EXPECT_EQ(config::SteadyStateOf(std::vector<config::SignalInfo>{}).size(), 0);
}

}  // namespace
}  // namespace neurodmc::steptest
