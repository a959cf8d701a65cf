#include "tools/metrics/cycle_accumulator.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

namespace neurodmc::metrics {
namespace {

// Two CVs, one MV, T = 0.5; every number below is exact in binary, so the figures worked
// out by hand must come out bit for bit.
TEST(CycleAccumulatorTest, SumsTheIseAndTheRmsOfTheDisturbanceMovesAsWorkedOutByHand) {
  CycleAccumulator cycle(2, 1, 0.5);
  // k   y            r           ΔU_d   (r − y)²
  // 0   (1, 0)       (2, 0)      2      (1, 0)
  // 1   (0, 2)       (2, 0)      −2     (4, 4)
  // 2   (2.5, −1)    (2, 0)      2      (0.25, 1)
  // 3   (2, 0.5)     (2, 0)      −2     (0, 0.25)
  cycle.Add(Eigen::Vector2d(1, 0), Eigen::Vector2d(2, 0), Eigen::VectorXd::Constant(1, 2));
  cycle.Add(Eigen::Vector2d(0, 2), Eigen::Vector2d(2, 0), Eigen::VectorXd::Constant(1, -2));
  cycle.Add(Eigen::Vector2d(2.5, -1), Eigen::Vector2d(2, 0), Eigen::VectorXd::Constant(1, 2));
  cycle.Add(Eigen::Vector2d(2, 0.5), Eigen::Vector2d(2, 0), Eigen::VectorXd::Constant(1, -2));
  EXPECT_EQ(cycle.samples(), 4);
  const CycleStats stats = cycle.Stats();
  ASSERT_EQ(stats.ise.size(), 2);
  ASSERT_EQ(stats.dud_rms.size(), 1);
  EXPECT_EQ(stats.ise(0), 0.5 * (1 + 4 + 0.25 + 0));  // 2.625
  EXPECT_EQ(stats.ise(1), 0.5 * (0 + 4 + 1 + 0.25));  // 2.625
  EXPECT_EQ(stats.dud_rms(0), 2.0);                   // √((4 + 4 + 4 + 4) / 4)
  EXPECT_EQ(stats.Total(), 5.25);
}

// Awkward numbers against a plain loop: T · Σ (r − y)² and √(Σ ΔU_d² / N), to round-off.
TEST(CycleAccumulatorTest, AgreesWithAPlainLoopOnAwkwardNumbers) {
  const int n = 37;
  const double t = 1.0 / 3.0;
  CycleAccumulator cycle(3, 2, t);
  double ise[3] = {0, 0, 0};
  double dud_squares[2] = {0, 0};
  for (int k = 0; k < n; ++k) {
    double y[3], r[3], dud[2];
    for (int i = 0; i < 3; ++i) {
      y[i] = std::sin(0.7 * k + i);
      r[i] = 0.1 * i + (k > 10 ? 0.2 : 0.0);
      ise[i] += (r[i] - y[i]) * (r[i] - y[i]);
    }
    for (int j = 0; j < 2; ++j) {
      dud[j] = std::cos(1.3 * k - j) / 7.0;
      dud_squares[j] += dud[j] * dud[j];
    }
    cycle.Add(Eigen::Map<Eigen::Vector3d>(y), Eigen::Map<Eigen::Vector3d>(r),
              Eigen::Map<Eigen::Vector2d>(dud));
  }
  const CycleStats stats = cycle.Stats();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(stats.ise(i), t * ise[i], 1e-12 * t * ise[i]) << i;
  for (int j = 0; j < 2; ++j) {
    const double rms = std::sqrt(dud_squares[j] / n);
    EXPECT_NEAR(stats.dud_rms(j), rms, 1e-12 * rms) << j;
  }
  EXPECT_NEAR(stats.Total(), t * (ise[0] + ise[1] + ise[2]), 1e-12 * stats.Total());
}

TEST(CycleAccumulatorTest, AnEmptyCycleIsZeroNotNan) {
  const CycleAccumulator cycle(2, 3, 3.0);
  const CycleStats stats = cycle.Stats();
  EXPECT_EQ(cycle.samples(), 0);
  EXPECT_EQ(stats.ise, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(stats.dud_rms, Eigen::VectorXd::Zero(3));
  EXPECT_EQ(stats.Total(), 0.0);
}

TEST(CycleAccumulatorTest, ResetStartsANewCycleThatOwesNothingToTheLastOne) {
  CycleAccumulator reused(1, 1, 2.0);
  reused.Add(Eigen::VectorXd::Constant(1, 5.0), Eigen::VectorXd::Zero(1),
             Eigen::VectorXd::Constant(1, 9.0));
  reused.Reset();
  EXPECT_EQ(reused.samples(), 0);
  EXPECT_EQ(reused.Stats().Total(), 0.0);
  CycleAccumulator fresh(1, 1, 2.0);
  for (CycleAccumulator* c : {&reused, &fresh}) {
    c->Add(Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Constant(1, 1.0),
           Eigen::VectorXd::Constant(1, 0.25));
  }
  EXPECT_EQ(reused.Stats().ise, fresh.Stats().ise);
  EXPECT_EQ(reused.Stats().dud_rms, fresh.Stats().dud_rms);
  EXPECT_EQ(reused.Stats().ise(0), 2.0 * 0.25);
  EXPECT_EQ(reused.Stats().dud_rms(0), 0.25);
}

}  // namespace
}  // namespace neurodmc::metrics
