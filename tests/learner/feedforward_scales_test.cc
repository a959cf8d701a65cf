// Scales and the window from the model (learner/LEARNING.md), against hand computations.
#include "learner/feedforward_scales.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "learner/model_timing.h"

namespace neurodmc::learner {
namespace {

TEST(FeedforwardScalesTest, WoodBerryByCramersRule) {
  Eigen::Matrix2d g;
  g << 12.8, -18.9, 6.6, -19.8;
  const Eigen::Vector2d gd(3.8, 4.9);
  const FeedforwardScales s = ScalesFromSteadyState(g, gd, Eigen::VectorXd::Constant(1, 0.5));
  const double det = g(0, 0) * g(1, 1) - g(0, 1) * g(1, 0);
  const Eigen::Vector2d f(-(g(1, 1) * gd(0) - g(0, 1) * gd(1)) / det,
                          -(-g(1, 0) * gd(0) + g(0, 0) * gd(1)) / det);
  EXPECT_NEAR(s.feedforward_gain(0, 0), f(0), 1e-12);
  EXPECT_NEAR(s.feedforward_gain(1, 0), f(1), 1e-12);
  EXPECT_NEAR(s.largest_feedforward(0), 0.5 * std::abs(f(0)), 1e-12);
  EXPECT_NEAR(s.output_scale(1), 2 * 0.5 * std::abs(f(1)), 1e-12);
  EXPECT_NEAR(s.output_scale(0), 0.135, 1e-3);  // LEARNING.md's figures
  EXPECT_NEAR(s.output_scale(1), 0.292, 1e-3);
  EXPECT_EQ(s.disturbance_scale(0), 0.5);
  EXPECT_EQ(s.rank, 2);
  // The feedforward cancels the disturbance at steady state.
  EXPECT_LT((g * s.feedforward_gain + gd).norm(), 1e-12);
}

TEST(FeedforwardScalesTest, TheWorstCaseAddsOverTheDisturbancesRanges) {
  const Eigen::Matrix2d g = Eigen::Vector2d(2.0, 4.0).asDiagonal();
  Eigen::Matrix2d gd;
  gd << 1.0, -2.0, 4.0, 8.0;
  const FeedforwardScales s = ScalesFromSteadyState(g, gd, Eigen::Vector2d(1.0, 3.0));
  // F = −G⁻¹G_d = [[−0.5, 1], [−1, −2]]: MV 0 needs 0.5·1 + 1·3, MV 1 1·1 + 2·3.
  EXPECT_NEAR(s.largest_feedforward(0), 3.5, 1e-12);
  EXPECT_NEAR(s.largest_feedforward(1), 7.0, 1e-12);
}

TEST(FeedforwardScalesTest, ASingularGainAsksNoMvForWhatNoMvReaches) {
  Eigen::Matrix2d g;
  g << 1.0, 2.0, 2.0, 4.0;  // rank 1: the MVs move the CVs only along (1, 2)
  const Eigen::Vector2d gd(1.0, 0.0);
  const FeedforwardScales s = ScalesFromSteadyState(g, gd, Eigen::VectorXd::Ones(1));
  EXPECT_EQ(s.rank, 1);
  EXPECT_TRUE(std::isinf(s.condition));
  // The residual G F + G_d is orthogonal to G's range: the least-squares feedforward.
  const Eigen::Vector2d residual = g * s.feedforward_gain + gd;
  EXPECT_NEAR(residual.dot(Eigen::Vector2d(1.0, 2.0)), 0.0, 1e-12);
  // And the least-norm one: F lies in the row space of G, along (1, 2).
  EXPECT_NEAR(s.feedforward_gain(0, 0) * 2.0 - s.feedforward_gain(1, 0), 0.0, 1e-12);
}

TEST(FeedforwardScalesTest, MoreCvsThanMvsGetsTheLeastSquaresFeedforward) {
  Eigen::MatrixXd g(3, 2);
  g << 1.0, 0.5, -0.3, 2.0, 0.8, 0.1;
  const Eigen::Vector3d gd(0.4, -1.0, 0.7);
  const FeedforwardScales s = ScalesFromSteadyState(g, gd, Eigen::VectorXd::Ones(1));
  const Eigen::Vector2d normal = -(g.transpose() * g).ldlt().solve(g.transpose() * gd);
  EXPECT_LT((s.feedforward_gain.col(0) - normal).norm(), 1e-12);
}

TEST(FeedforwardScalesTest, AnMvNoDisturbanceNeedsGetsTheFloor) {
  const Eigen::Matrix2d g = Eigen::Matrix2d::Identity();
  const Eigen::Vector2d gd(2.0, 0.0);
  const FeedforwardScales s = ScalesFromSteadyState(g, gd, Eigen::VectorXd::Ones(1));
  EXPECT_NEAR(s.output_scale(0), 4.0, 1e-12);
  EXPECT_NEAR(s.output_scale(1), 0.05 * 4.0, 1e-12);
}

TEST(FeedforwardScalesTest, ItSaysWhyWhenThereIsNothingToLearnOrTheSizesDoNotFit) {
  const Eigen::Matrix2d g = Eigen::Matrix2d::Identity();
  EXPECT_THROW(ScalesFromSteadyState(g, Eigen::Vector2d::Zero(), Eigen::VectorXd::Ones(1)),
               std::invalid_argument);
  EXPECT_THROW(ScalesFromSteadyState(g, Eigen::Vector3d::Ones(), Eigen::VectorXd::Ones(1)),
               std::invalid_argument);
  EXPECT_THROW(ScalesFromSteadyState(g, Eigen::Vector2d::Ones(), Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
}

// A first-order-plus-dead-time element sampled exactly: S_j = K(1 − e^{−(j−θ)/τ}) for j > θ.
Eigen::MatrixXd Fopdt(double gain, double tau, int dead, int horizon) {
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(horizon, 1);
  for (int j = 1; j <= horizon; ++j) {
    if (j > dead) s(j - 1, 0) = gain * (1.0 - std::exp(-(j - dead) / tau));
  }
  return s;
}

TEST(ModelTimingTest, DeadTimeAndTimeConstantOfASampledFopdt) {
  const std::vector<ElementTiming> t = TimingOf(Fopdt(-3.0, 5.0, 4, 120), 1);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_TRUE(t[0].responds);
  EXPECT_EQ(t[0].dead_time, 4);
  EXPECT_EQ(t[0].time_constant, 5);  // 63 % at j − θ = τ
  EXPECT_NEAR(t[0].gain, -3.0, 1e-9);
}

TEST(ModelTimingTest, TheWindowCoversTheDisturbancesLeadOverTheMvAndItsLag) {
  // The MV answers after 1 sample; the disturbance arrives after 6 with τ = 4: the network
  // must hold D for 6 − 1 + 3 · 4 = 17 samples, delays 0..17.
  const std::vector<int> delays =
      DelaysFromModel(Fopdt(1.0, 3.0, 1, 80), Fopdt(1.0, 4.0, 6, 80), 1);
  ASSERT_EQ(delays.size(), 18u);
  EXPECT_EQ(delays.front(), 0);
  EXPECT_EQ(delays.back(), 17);
  // A disturbance faster than the MV needs only its own lag, but at least 4 delays.
  EXPECT_EQ(DelaysFromModel(Fopdt(1.0, 3.0, 5, 80), Fopdt(1.0, 1.0, 0, 80), 1).size(), 4u);
  // And at most 32.
  EXPECT_EQ(DelaysFromModel(Fopdt(1.0, 3.0, 0, 200), Fopdt(1.0, 40.0, 9, 200), 1).size(), 32u);
}

}  // namespace
}  // namespace neurodmc::learner
