#include "tools/steptest/step_test_recorder.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace neurodmc::steptest {
namespace {

controller::StepTestPlan SmallPlan() {
  controller::StepTestSettings settings;
  settings.base = Eigen::Vector2d(1.95, 1.71);
  settings.step = Eigen::Vector2d(0.1, 0.2);
  settings.hold = 2;
  settings.settle = 1;
  return controller::StepTestPlan(settings);  // 1 + 2 · 2 · 2 = 9 samples
}

Eigen::VectorXd Y(double k) { return Eigen::Vector2d(96.0 + k, 0.5 + k); }
Eigen::VectorXd D(double k) { return Eigen::VectorXd::Constant(1, 2.45 + k); }

TEST(StepTestRecorderTest, TheFirstMeasurementIsSampleZeroAndEachIsAnsweredFromThePlan) {
  const controller::StepTestPlan plan = SmallPlan();
  StepTestRecorder recorder(plan, 2, 1, 3.0);
  // A plant that has run before: its sequence numbers start at 500. The disturbance of the
  // first sample comes before its measurement, and one older than the start too.
  EXPECT_TRUE(recorder.OnDisturbance(499, D(-1)));
  EXPECT_TRUE(recorder.OnDisturbance(500, D(0)));
  for (int k = 0; k < plan.total_samples(); ++k) {
    const auto answer = recorder.OnMeasurement(500 + k, Y(k));
    ASSERT_TRUE(answer);
    EXPECT_EQ(answer->index, k);
    EXPECT_EQ(answer->u, plan.inputs().row(k).transpose());
    if (k > 0) {
      EXPECT_TRUE(recorder.OnDisturbance(500 + k, D(k)));  // after the measurement
    }
    EXPECT_EQ(recorder.complete(), k + 1 == plan.total_samples());
  }
  EXPECT_EQ(*recorder.first_sequence(), 500u);
  const controller::StepTestRecord record = recorder.Record();
  EXPECT_EQ(record.sample_time, 3.0);
  EXPECT_EQ(record.inputs, plan.inputs());
  for (int k = 0; k < plan.total_samples(); ++k) {
    EXPECT_EQ(record.outputs.row(k).transpose(), Y(k));
    EXPECT_EQ(record.disturbances(k, 0), 2.45 + k);  // the one before the start is not in
  }
}

TEST(StepTestRecorderTest, RepeatsChangeNothingAndTheEndLeavesTheMvsAtTheBase) {
  const controller::StepTestPlan plan = SmallPlan();
  StepTestRecorder recorder(plan, 2, 0, 1.0);  // no disturbance: only measurements needed
  ASSERT_TRUE(recorder.OnMeasurement(0, Y(0)));
  ASSERT_TRUE(recorder.OnMeasurement(1, Y(1)));
  const auto again = recorder.OnMeasurement(1, Y(42));  // a re-offered sample
  ASSERT_TRUE(again);
  EXPECT_EQ(again->u, plan.inputs().row(1).transpose());
  EXPECT_EQ(recorder.measurements(), 2);
  for (int k = 2; k < plan.total_samples(); ++k) ASSERT_TRUE(recorder.OnMeasurement(k, Y(k)));
  EXPECT_TRUE(recorder.complete());
  EXPECT_EQ(recorder.Record().outputs.row(1).transpose(), Y(1));
  const auto after = recorder.OnMeasurement(100, Y(100));
  ASSERT_TRUE(after);
  EXPECT_EQ(after->index, 100);
  EXPECT_EQ(after->u, plan.settings().base);
  EXPECT_EQ(recorder.measurements(), plan.total_samples());
}

// Real time: the plant advances sample k with the newest control it has when its clock
// ticks, then writes y(k+1). A control written after that was late; the record says what
// was really applied.
TEST(StepTestRecorderTest, LateControlsAreRecordedAsTheMvsThePlantHeld) {
  const controller::StepTestPlan plan = SmallPlan();  // u1 steps up at sample 1, back at 3
  StepTestRecorder recorder(plan, 2, 0, 1.0);
  for (int k = 0; k < plan.total_samples(); ++k) {
    const double tick = 10.0 * k;  // y(k) written at 10 k s
    ASSERT_TRUE(recorder.OnMeasurement(k, Y(k), nullptr, tick));
    // Every control 1 s after its measurement, but those of samples 1 and 5 after the
    // next tick (the step up and the step of u2 come one sample late; 6 is in time again).
    recorder.OnControlWritten(k, tick + ((k == 1 || k == 5) ? 10.5 : 1.0));
  }
  long late = -1;
  const controller::StepTestRecord record = recorder.Record(&late);
  EXPECT_EQ(late, 2);
  Eigen::MatrixXd applied = plan.inputs();
  applied.row(1) = plan.inputs().row(0);
  applied.row(5) = plan.inputs().row(4);
  EXPECT_EQ(record.inputs, applied);
  // Without timestamps (or in lockstep, where none is late) the plan is the record.
  StepTestRecorder untimed(plan, 2, 0, 1.0);
  for (int k = 0; k < plan.total_samples(); ++k) ASSERT_TRUE(untimed.OnMeasurement(k, Y(k)));
  EXPECT_EQ(untimed.Record(&late).inputs, plan.inputs());
  EXPECT_EQ(late, 0);
}

TEST(StepTestRecorderTest, MalformedAndEarlySamplesAreRefusedWithTheReason) {
  const controller::StepTestPlan plan = SmallPlan();
  StepTestRecorder recorder(plan, 2, 1, 1.0);
  StepTestRecorder::Refusal why;
  EXPECT_FALSE(recorder.OnMeasurement(10, Eigen::VectorXd::Zero(3), &why));
  EXPECT_EQ(why, StepTestRecorder::Refusal::kWrongSize);
  EXPECT_FALSE(recorder.OnMeasurement(10, Eigen::Vector2d(1.0, std::nan("")), &why));
  EXPECT_EQ(why, StepTestRecorder::Refusal::kNotFinite);
  EXPECT_FALSE(recorder.first_sequence());  // a bad sample does not start the test
  ASSERT_TRUE(recorder.OnMeasurement(10, Y(0), &why));
  EXPECT_EQ(why, StepTestRecorder::Refusal::kNone);
  EXPECT_FALSE(recorder.OnMeasurement(9, Y(0), &why));
  EXPECT_EQ(why, StepTestRecorder::Refusal::kBeforeStart);
  EXPECT_FALSE(recorder.OnDisturbance(10, Eigen::Vector2d(1.0, 2.0)));
  EXPECT_FALSE(recorder.OnDisturbance(10, Eigen::VectorXd::Constant(1, INFINITY)));
  EXPECT_FALSE(recorder.complete());
  EXPECT_THROW((void)recorder.Record(), std::logic_error);
  EXPECT_THROW(StepTestRecorder(plan, 0, 1, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace neurodmc::steptest
