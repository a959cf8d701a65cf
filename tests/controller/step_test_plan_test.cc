#include "controller/step_test_plan.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace neurodmc::controller {
namespace {

StepTestSettings TwoMvs() {
  StepTestSettings settings;
  settings.base = Eigen::Vector2d(1.95, 1.71);
  settings.step = Eigen::Vector2d(0.1, -0.2);
  settings.hold = 2;
  settings.repeats = 2;
  settings.settle = 3;
  return settings;
}

TEST(StepTestPlanTest, StepsEachMvInTurnAndReturnsToTheBase) {
  const StepTestPlan plan(TwoMvs());
  // settle + MVs · repeats · (step + return) · hold
  ASSERT_EQ(plan.total_samples(), 3 + 2 * 2 * 2 * 2);
  const Eigen::Vector2d base(1.95, 1.71);
  // Written out by hand: which MV is off its base, and by how much, at every sample.
  const double expected_offset[19][2] = {{0, 0},    {0, 0},    {0, 0},           // settle
                                         {0.1, 0},  {0.1, 0},  {0, 0}, {0, 0},   // u1, repeat 1
                                         {0.1, 0},  {0.1, 0},  {0, 0}, {0, 0},   // u1, repeat 2
                                         {0, -0.2}, {0, -0.2}, {0, 0}, {0, 0},   // u2, repeat 1
                                         {0, -0.2}, {0, -0.2}, {0, 0}, {0, 0}};  // u2, repeat 2
  for (int k = 0; k < plan.total_samples(); ++k) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_DOUBLE_EQ(plan.inputs()(k, j), base(j) + expected_offset[k][j]) << "k " << k;
    }
  }
  EXPECT_EQ(plan.InputAt(plan.total_samples()), base);  // beyond the end: left at the base
  EXPECT_EQ(plan.InputAt(1000), base);
  EXPECT_EQ(plan.InputAt(4), plan.inputs().row(4).transpose());
}

TEST(StepTestPlanTest, BothDirectionsStepUpThenDownAroundTheBase) {
  StepTestSettings settings = TwoMvs();
  settings.both_directions = true;
  settings.repeats = 1;
  settings.settle = 0;
  const StepTestPlan plan(settings);
  ASSERT_EQ(plan.total_samples(), 2 * 4 * 2);
  const Eigen::VectorXd u1 = plan.inputs().col(0).head(8);
  Eigen::VectorXd expected(8);
  expected << 2.05, 2.05, 1.95, 1.95, 1.85, 1.85, 1.95, 1.95;
  EXPECT_TRUE(u1.isApprox(expected, 1e-15)) << u1.transpose();
  // Symmetric: on average each MV sits at its base.
  EXPECT_TRUE(plan.inputs().colwise().mean().transpose().isApprox(settings.base, 1e-14));
}

TEST(StepTestPlanTest, OnlyOneMvIsOffItsBaseAtATime) {
  StepTestSettings settings = TwoMvs();
  settings.base = Eigen::Vector3d(0.0, 10.0, -5.0);
  settings.step = Eigen::Vector3d(1.0, 2.0, 3.0);
  settings.both_directions = true;
  const StepTestPlan plan(settings);
  for (int k = 0; k < plan.total_samples(); ++k) {
    const auto off = (plan.inputs().row(k).transpose() - settings.base).array() != 0.0;
    EXPECT_LE(off.count(), 1) << "k " << k;
  }
}

TEST(StepTestPlanTest, SegmentsCoverThePlanAndNameWhatMoves) {
  const StepTestPlan plan(TwoMvs());
  int next = 0;
  for (const StepTestSegment& segment : plan.segments()) {
    EXPECT_EQ(segment.start, next);
    next += segment.samples;
  }
  EXPECT_EQ(next, plan.total_samples());
  EXPECT_EQ(plan.SegmentAt(0).input, -1);
  EXPECT_EQ(plan.SegmentAt(3).input, 0);
  EXPECT_EQ(plan.SegmentAt(4).offset, 0.1);
  EXPECT_EQ(plan.SegmentAt(5).offset, 0.0);
  EXPECT_EQ(plan.SegmentAt(7).repeat, 1);
  EXPECT_EQ(plan.SegmentAt(11).input, 1);
  EXPECT_EQ(&plan.SegmentAt(500), &plan.segments().back());
  EXPECT_EQ(plan.Describe(plan.SegmentAt(0)), "settling at the base");
  EXPECT_EQ(plan.Describe(plan.SegmentAt(11), {"reflux", "steam"}), "steam -0.2 (repeat 1/2)");
  EXPECT_EQ(plan.Describe(plan.SegmentAt(9)), "u1 back at the base (repeat 2/2)");
}

TEST(StepTestPlanTest, RejectsBadSettingsWithTheValue) {
  auto message = [](StepTestSettings settings) {
    try {
      StepTestPlan plan(std::move(settings));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  StepTestSettings settings = TwoMvs();
  settings.step = Eigen::Vector2d(0.1, 0.0);
  EXPECT_NE(message(settings).find("MV 2"), std::string::npos) << message(settings);
  settings = TwoMvs();
  settings.step = Eigen::Vector3d(0.1, 0.1, 0.1);
  EXPECT_NE(message(settings).find("one step per MV (2), got 3"), std::string::npos);
  settings = TwoMvs();
  settings.hold = 0;
  EXPECT_NE(message(settings).find("hold"), std::string::npos);
  settings = TwoMvs();
  settings.repeats = 0;
  EXPECT_NE(message(settings).find("repeats"), std::string::npos);
  settings = TwoMvs();
  settings.settle = -1;
  EXPECT_NE(message(settings).find("settle"), std::string::npos);
  settings = TwoMvs();
  settings.base(0) = std::nan("");
  EXPECT_NE(message(settings).find("not finite"), std::string::npos);
}

}  // namespace
}  // namespace neurodmc::controller
