// The network's effect on the DMC's estimate (controller/network_effect.h) against truths
// computed by hand: the pulse responses of a model, and the first sample of the closed loop.
#include "controller/network_effect.h"

#include <gtest/gtest.h>

#include <vector>

namespace neurodmc::controller {
namespace {

// One CV, one MV, no disturbance: S_1 = 0.5, S_2 = 0.8, then S_j = 1 exactly, up to a
// horizon well past the settling (the pulses from j = 4 on are exactly zero).
StepResponseModel SettlesExactly(int horizon) {
  StepResponseModel model;
  model.sample_time = 1.0;
  model.horizon = horizon;
  model.input_steps = Eigen::MatrixXd::Ones(horizon, 1);
  model.input_steps(0, 0) = 0.5;
  model.input_steps(1, 0) = 0.8;
  model.disturbance_steps = Eigen::MatrixXd::Zero(horizon, 0);
  return model;
}

TEST(NetworkEffectTest, IsThePulseResponseScaledAndDropsAZeroTail) {
  const StepResponseModel model = SettlesExactly(20);
  const std::vector<Eigen::MatrixXd> all = NetworkEffect(model, Eigen::VectorXd::Constant(1, 2.0),
                                                         Eigen::VectorXd::Constant(1, 3.0), 0.0);
  // Γ (S_j − S_{j−1}) s = 2 · pulse · 3; the exactly-zero tail goes even at fraction 0.
  ASSERT_EQ(all.size(), 3u);
  EXPECT_DOUBLE_EQ(all[0](0, 0), 6.0 * 0.5);
  EXPECT_DOUBLE_EQ(all[1](0, 0), 6.0 * 0.3);
  EXPECT_DOUBLE_EQ(all[2](0, 0), 6.0 * 0.2);
}

// Found by tests/fuzz (a scenario with `horizon: 400`): the closed-loop simulation took its
// pulses from NetworkEffect, whose tail drop had removed the zero ones, and convolved up to
// the horizon past their end (ASan: heap-use-after-free). It must use every pulse.
TEST(NetworkEffectTest, TheClosedLoopOfAModelThatSettlesWithinItsHorizonUsesEveryPulse) {
  const StepResponseModel model = SettlesExactly(30);
  DmcTuning tuning{10, 2, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Constant(1, 0.1)};
  const std::vector<Eigen::MatrixXd> effect =
      ClosedLoopNetworkEffect(model, tuning, Eigen::VectorXd::Constant(1, 2.0), 0.0);
  ASSERT_FALSE(effect.empty());
  // At j = 1 the DMC has not answered yet: y(1) = S_1 · (unit · s).
  EXPECT_DOUBLE_EQ(effect[0](0, 0), 0.5 * 2.0);
  for (const Eigen::MatrixXd& a : effect) EXPECT_TRUE(a.allFinite());
}

}  // namespace
}  // namespace neurodmc::controller
