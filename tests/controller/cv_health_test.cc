// Each CV's state from its readings: GOOD → PRED (up to its budget) → DROP, or SHED when it
// is critical, and back to GOOD through a set-point ramp.
#include "controller/cv_health.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace neurodmc::controller {
namespace {

using Bad = Eigen::Array<bool, Eigen::Dynamic, 1>;

Bad Marks(bool first, bool second) {
  Bad bad(2);
  bad << first, second;
  return bad;
}

BadValuePolicy Policy(int budget_first, int budget_second, bool critical_second = false) {
  BadValuePolicy policy;
  policy.budget = Eigen::Vector2i(budget_first, budget_second);
  policy.critical = {false, critical_second};
  policy.return_samples = 4;
  return policy;
}

TEST(CvHealthTest, ABadCvIsPredictedForItsBudgetThenDroppedThenRampsBack) {
  CvHealth health(Policy(-1, 3), 2);
  const Eigen::Vector2d y(0.1, 0.8);
  for (int k = 1; k <= 3; ++k) {
    health.Update(Marks(false, true), y);
    EXPECT_EQ(health.state(1), CvState::kPredicted) << k;
    EXPECT_EQ(health.predicted(), 0b10u);
    EXPECT_TRUE(health.degraded());
  }
  health.Update(Marks(false, true), y);
  EXPECT_EQ(health.state(1), CvState::kDropped);
  EXPECT_EQ(health.dropped(), 0b10u);
  EXPECT_EQ(health.predicted(), 0u);
  EXPECT_FALSE(health.shed());
  health.Update(Marks(false, true), y);
  EXPECT_EQ(health.drops(), 1u);  // dropped once, however long
  EXPECT_EQ(health.bad_reads(), 5u);

  // Good again at 0.8 with the target at 0: the set point goes 0.6, 0.4, 0.2, 0.
  health.Update(Marks(false, false), y);
  EXPECT_EQ(health.state(1), CvState::kGood);
  EXPECT_EQ(health.dropped(), 0u);
  Eigen::VectorXd setpoint;
  const Eigen::Vector2d target(0.0, 0.0);
  for (const double expected : {0.6, 0.4, 0.2, 0.0}) {
    EXPECT_TRUE(health.degraded());  // learning stays paused on the way back
    health.RampSetpoint(target, &setpoint);
    EXPECT_NEAR(setpoint[1], expected, 1e-15);
    EXPECT_EQ(setpoint[0], 0.0);  // the other CV is not touched
    health.Update(Marks(false, false), y);
  }
  EXPECT_FALSE(health.degraded());
  health.RampSetpoint(target, &setpoint);
  EXPECT_EQ(setpoint, target);
}

TEST(CvHealthTest, AShortOutageWithinTheBudgetComesBackWithoutARamp) {
  CvHealth health(Policy(2, 2), 2);
  health.Update(Marks(true, false), Eigen::Vector2d(0, 0));
  health.Update(Marks(true, false), Eigen::Vector2d(0, 0));
  EXPECT_EQ(health.state(0), CvState::kPredicted);
  health.Update(Marks(false, false), Eigen::Vector2d(0.5, 0));
  EXPECT_EQ(health.state(0), CvState::kGood);
  EXPECT_FALSE(health.degraded());  // it was controlled all along, on its prediction
  health.Update(Marks(true, false), Eigen::Vector2d(0, 0));
  health.Update(Marks(true, false), Eigen::Vector2d(0, 0));
  EXPECT_EQ(health.state(0), CvState::kPredicted);  // the count starts again after a good read
  EXPECT_EQ(health.drops(), 0u);
}

TEST(CvHealthTest, ACriticalCvPastItsBudgetShedsAndEveryCvRampsBack) {
  CvHealth health(Policy(5, 1, /*critical_second=*/true), 2);
  health.Update(Marks(false, true), Eigen::Vector2d(0.2, 0));
  EXPECT_EQ(health.state(1), CvState::kPredicted);
  EXPECT_FALSE(health.shed());
  health.Update(Marks(false, true), Eigen::Vector2d(0.2, 0));
  EXPECT_EQ(health.state(1), CvState::kShed);
  EXPECT_TRUE(health.shed());
  EXPECT_EQ(health.sheds(), 1u);
  health.Update(Marks(false, false), Eigen::Vector2d(0.2, -0.4));
  EXPECT_FALSE(health.shed());
  Eigen::VectorXd setpoint;
  health.RampSetpoint(Eigen::Vector2d(1.0, 0.0), &setpoint);
  EXPECT_NEAR(setpoint[0], 0.2 + 0.25 * 0.8, 1e-15);  // both start where they are
  EXPECT_NEAR(setpoint[1], -0.4 + 0.25 * 0.4, 1e-15);
}

TEST(CvHealthTest, EveryCvDroppedHoldsTheController) {
  CvHealth health(Policy(0, 0), 2);
  health.Update(Marks(true, false), Eigen::Vector2d(0, 0));
  EXPECT_EQ(health.state(0), CvState::kDropped);  // budget 0: dropped at once
  EXPECT_FALSE(health.shed());
  health.Update(Marks(true, true), Eigen::Vector2d(0, 0));
  EXPECT_TRUE(health.shed());  // nothing left to control
  health.Reset();
  EXPECT_FALSE(health.degraded());
  EXPECT_EQ(health.state(0), CvState::kGood);
}

TEST(CvHealthTest, APolicyThatDoesNotFitIsRefused) {
  EXPECT_THROW(CvHealth(Policy(1, 1), 3), std::invalid_argument);
  EXPECT_THROW(CvHealth(Policy(-2, 1), 2), std::invalid_argument);
  EXPECT_THROW(CvHealth(Policy(1, -1, /*critical_second=*/true), 2), std::invalid_argument);
  BadValuePolicy no_return = Policy(1, 1);
  no_return.return_samples = 0;
  EXPECT_THROW(CvHealth(no_return, 2), std::invalid_argument);
  EXPECT_EQ(Policy(1, 2, true).Droppable(), 0b01u);
  EXPECT_STREQ(ToString(CvState::kPredicted), "PRED");
}

}  // namespace
}  // namespace neurodmc::controller
