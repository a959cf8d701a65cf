#include "tools/steptest/step_test_session.h"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "tests/support/log_capture.h"

namespace neurodmc::steptest {
namespace {

using End = StepTestSession::End;
using neurodmc::testing::LogCapture;

config::PlantFile Plant() {
  config::PlantFile plant;
  plant.name = "column";
  plant.time_unit = "min";
  plant.sample_time = 3.0;
  plant.outputs = {{"x_d", "mol%", 96.25}, {"x_b", "mol%", 0.5}};
  plant.inputs = {{"R", "lb/min", 1.95}, {"S", "lb/min", 1.71}};
  plant.disturbances = {{"F", "lb/min", 2.45}};
  return plant;
}

controller::StepTestPlan Plan() {
  controller::StepTestSettings settings;
  settings.base = Eigen::Vector2d(1.95, 1.71);
  settings.step = Eigen::Vector2d(0.1, 0.2);
  settings.hold = 2;
  settings.settle = 1;
  return controller::StepTestPlan(settings);  // 1 + 2 · 2 · 2 = 9 samples
}

Eigen::VectorXd Y(double k) { return Eigen::Vector2d(96.0 + k, 0.5 - k); }
Eigen::VectorXd D(double k) { return Eigen::VectorXd::Constant(1, 2.45 + k); }

bool Never() { return false; }

// A plant in another thread: sequence numbers from 100, each measurement answered and its
// control written, as the listeners do.
void RunPlant(StepTestSession& session, int samples) {
  for (int k = 0; k < samples; ++k) {
    session.OnDisturbance(100 + k, D(k));
    const auto answer = session.OnMeasurement(100 + k, Y(k), 10.0 * k);
    ASSERT_TRUE(answer);
    ASSERT_EQ(answer->index, k);
    session.OnControlWritten(answer->index, 10.0 * k + 1.0);
  }
}

TEST(StepTestSessionTest, ACompleteTestEndsTheWaitAndSaysWhatItDid) {
  const controller::StepTestPlan plan = Plan();
  const config::PlantFile plant = Plant();
  StepTestSession session(plan, plant, {42, "north"});
  LogCapture log;
  std::thread feeder(RunPlant, std::ref(session), plan.total_samples());
  const End end = session.Wait(60.0, Never);
  feeder.join();
  ASSERT_EQ(end, End::kComplete) << log.text();
  EXPECT_EQ(session.ExitCode(end), 0);
  EXPECT_TRUE(session.recorder().complete());
  EXPECT_GE(session.wall_seconds(), 0.0);
  // One progress line per segment of the plan, when its first control leaves.
  for (const char* line : {"[info] sample 0/9 (0 %): settling at the base\n",
                           "[info] sample 1/9 (11 %): R +0.1 (repeat 1/1)\n",
                           "[info] sample 3/9 (33 %): R back at the base (repeat 1/1)\n",
                           "[info] sample 5/9 (56 %): S +0.2 (repeat 1/1)\n",
                           "[info] sample 7/9 (78 %): S back at the base (repeat 1/1)\n"}) {
    EXPECT_TRUE(log.Contains(line)) << line << log.text();
  }
  EXPECT_FALSE(log.Contains("sample 2/9")) << log.text();  // not a new segment

  StepTestSetup setup;
  setup.plan = plan.settings();
  setup.identification.horizon = 2;
  const StepTestSummary summary = session.Summary(setup);
  EXPECT_EQ(summary.plant, "column");
  EXPECT_EQ(summary.time_unit, "min");
  EXPECT_EQ(summary.loop_id, "north");
  EXPECT_EQ(summary.domain, 42);
  EXPECT_EQ(summary.outputs, (std::vector<std::string>{"x_d", "x_b"}));
  EXPECT_EQ(summary.inputs, (std::vector<std::string>{"R", "S"}));
  EXPECT_EQ(summary.disturbances, (std::vector<std::string>{"F"}));
  EXPECT_EQ(summary.samples, 9);
  EXPECT_EQ(summary.first_sequence, 100u);
  EXPECT_EQ(summary.identification.horizon, 2);
  EXPECT_EQ(summary.wall_seconds, session.wall_seconds());
}

TEST(StepTestSessionTest, AMalformedMeasurementFailsTheTest) {
  const controller::StepTestPlan plan = Plan();
  const config::PlantFile plant = Plant();
  StepTestSession session(plan, plant, {1, "a"});
  LogCapture log;
  EXPECT_TRUE(session.OnMeasurement(0, Y(0), std::nan("")));
  EXPECT_FALSE(session.OnMeasurement(1, Eigen::VectorXd::Zero(3), std::nan("")));
  const End end = session.Wait(60.0, Never);
  EXPECT_EQ(end, End::kFailed);
  EXPECT_EQ(session.ExitCode(end), 1);
  EXPECT_TRUE(
      log.Contains("[error] measurement 1 is malformed (3 values, need 2 finite ones): "
                   "the test cannot go on"))
      << log.text();
}

TEST(StepTestSessionTest, AMalformedDisturbanceFailsTheTest) {
  const controller::StepTestPlan plan = Plan();
  const config::PlantFile plant = Plant();
  StepTestSession session(plan, plant, {1, "a"});
  LogCapture log;
  session.OnDisturbance(0, Eigen::VectorXd::Constant(1, std::nan("")));
  EXPECT_EQ(session.Wait(60.0, Never), End::kFailed);
  EXPECT_TRUE(log.Contains("[error] disturbance 0 is malformed (1 values, need 1 finite ones)"))
      << log.text();
}

TEST(StepTestSessionTest, AnOldReofferedSampleIsIgnoredNotAFailure) {
  const controller::StepTestPlan plan = Plan();
  const config::PlantFile plant = Plant();
  StepTestSession session(plan, plant, {1, "a"});
  LogCapture log;
  EXPECT_TRUE(session.OnMeasurement(10, Y(0), std::nan("")));
  EXPECT_FALSE(session.OnMeasurement(9, Y(0), std::nan("")));  // before the start
  const End end = session.Wait(60.0, [] { return true; });
  EXPECT_EQ(end, End::kStopped);
  EXPECT_EQ(session.ExitCode(end), 1);
  EXPECT_FALSE(log.Contains("malformed")) << log.text();
  EXPECT_TRUE(log.Contains("[info] stopped at sample 1 of 9: nothing written")) << log.text();
}

TEST(StepTestSessionTest, NoMeasurementWithinTheTimeoutIsATimeout) {
  const controller::StepTestPlan plan = Plan();
  const config::PlantFile plant = Plant();
  StepTestSession session(plan, plant, {17, "south"});
  LogCapture log;
  const End end = session.Wait(0.05, Never);
  EXPECT_EQ(end, End::kTimedOut);
  EXPECT_EQ(session.ExitCode(end), 3);
  EXPECT_EQ(session.wall_seconds(), 0.0);
  EXPECT_TRUE(
      log.Contains("[error] no measurement for 0.05 s, at sample 0 of 9 (is "
                   "neurodmc-plant running for at least 9 samples on domain 17, loop "
                   "'south'?)"))
      << log.text();
}

}  // namespace
}  // namespace neurodmc::steptest
