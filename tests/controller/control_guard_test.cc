// What a controller node never lets out: a non-finite control, one outside the MV range,
// a step on a reading outside its valid range.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "controller/controller_node.h"
#include "tests/controller/wood_berry_fixture.h"

namespace neurodmc::controller {
namespace {

TEST(ControlGuardTest, ANonFiniteControlIsHeldAndCounted) {
  learner::SupervisorSettings no_supervisor;  // only the guard here
  no_supervisor.enabled = false;
  NeuralDmc controller(testing::WoodBerryDmc(), testing::WoodBerryNeuralDmc(true).learner(),
                       no_supervisor);
  ControllerNode node(std::move(controller), false);
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.2);
  for (std::uint64_t k = 0; k < 5; ++k) {
    node.OnDisturbance(k, d);
    ASSERT_TRUE(node.OnMeasurement(k, 3.0 * k, Eigen::Vector2d(0.1, 0.0))->stepped);
  }
  const Eigen::VectorXd held = node.u();
  node.mutable_controller().mutable_learner().mutable_network().mutable_weights()[0](0, 0) =
      std::numeric_limits<double>::quiet_NaN();
  node.OnDisturbance(5, d);
  const auto out = node.OnMeasurement(5, 15.0, Eigen::Vector2d(0.1, 0.0));
  ASSERT_TRUE(out.has_value());
  EXPECT_TRUE(out->u->allFinite());
  EXPECT_EQ(*out->u, held);
  EXPECT_EQ(node.counters().guarded, 1u);
  EXPECT_TRUE(node.controller().dmc().u_dmc().allFinite()) << "the record stays finite";
}

// Found by tests/fuzz: with no valid range set, finite readings so large that the moves
// overflow were guarded (the MVs held), but the status still carried the split of the move
// that was not made: infinities went out.
TEST(ControlGuardTest, AnOverflowingMoveIsHeldAndItsStatusIsFinite) {
  ControllerNode node(testing::WoodBerryNeuralDmc(true), true);
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.2);
  // Readings at the edge of the doubles, alternating: the moves grow until they overflow.
  std::uint64_t k = 0;
  for (; k < 20 && node.counters().guarded == 0; ++k) {
    node.OnDisturbance(k, d);
    const double y = k % 2 == 0 ? 1.7e308 : -1.7e308;
    const Eigen::VectorXd held = node.u();
    const auto out = node.OnMeasurement(k, 3.0 * k, Eigen::Vector2d(y, y));
    ASSERT_TRUE(out.has_value());
    EXPECT_TRUE(out->u->allFinite());
    if (node.counters().guarded == 0) continue;
    EXPECT_EQ(*out->u, held) << "a guarded move holds the MVs";
    EXPECT_TRUE(out->step->dmc.delta_u_model.allFinite());
    EXPECT_TRUE(out->step->dmc.delta_u_disturbance.allFinite());
    EXPECT_TRUE(out->step->dmc.delta_u_total.allFinite());
    EXPECT_TRUE(out->step->dmc.disturbance_estimate.allFinite());
    EXPECT_TRUE(out->step->u_network.allFinite());
  }
  EXPECT_EQ(node.counters().guarded, 1u)
      << "the moves must overflow for this test to mean anything";
}

TEST(ControlGuardTest, AReadingOutsideItsValidRangeIsRejected) {
  ValidRanges ranges{Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, 10),
                     Eigen::VectorXd::Constant(1, -5), Eigen::VectorXd::Constant(1, 5)};
  ControllerNode node(testing::WoodBerryNeuralDmc(true), true, {}, ranges);
  node.OnDisturbance(0, Eigen::VectorXd::Constant(1, 0.1));
  ASSERT_TRUE(node.OnMeasurement(0, 0.0, Eigen::Vector2d(0.1, 0.0))->stepped);
  const auto weights = node.controller().learner().network().weights();
  node.OnDisturbance(1, Eigen::VectorXd::Constant(1, 0.1));
  EXPECT_EQ(node.OnMeasurement(1, 3.0, Eigen::Vector2d(1e300, 0.0))->rejection,
            Rejection::kOutOfRange);
  EXPECT_FALSE(node.OnDisturbance(2, Eigen::VectorXd::Constant(1, -1e300)).has_value());
  EXPECT_EQ(node.OnMeasurement(2, 6.0, Eigen::Vector2d(0.1, 0.0))->rejection,
            Rejection::kOutOfRange);
  EXPECT_EQ(node.counters().rejected, 2u);
  EXPECT_EQ(node.controller().learner().network().weights(), weights);
}

TEST(ControlGuardTest, AControlOutsideTheMvRangeIsNeverSent) {
  // The limits of the guard are the DMC's: with them the QP keeps the moves inside, so push
  // the network's part out instead (the QP bounds U_c + U_n, the guard whatever comes).
  DmcTuning tuning = testing::WoodBerryDmc().tuning();
  tuning.limits.u_min = Eigen::Vector2d(-0.5, -0.5);
  tuning.limits.u_max = Eigen::Vector2d(0.5, 0.5);
  Dmc dmc(testing::WoodBerryDmc().model(), tuning);
  ControllerNode node(NeuralDmc(std::move(dmc), std::nullopt), false);
  node.OnSetPoint(Eigen::Vector2d(50.0, -50.0));  // far beyond what the MVs can reach
  for (std::uint64_t k = 0; k < 20; ++k) {
    node.OnDisturbance(k, Eigen::VectorXd::Zero(1));
    const auto out = node.OnMeasurement(k, 3.0 * k, Eigen::Vector2d::Zero());
    ASSERT_TRUE(out.has_value());
    EXPECT_LE(out->u->cwiseAbs().maxCoeff(), 0.5 + 1e-9);
  }
  EXPECT_GT(node.counters().constrained, 0u);
  EXPECT_EQ(node.counters().guarded, 0u) << "the QP kept them inside";
}

}  // namespace
}  // namespace neurodmc::controller
