// QDMC: the DMC's moves under MV and CV limits, against the unconstrained gain, the limits
// themselves, and a loop that never saturated.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>

#include "controller/constrained_moves.h"
#include "controller/dmc.h"
#include "plant/transfer_function_plant.h"
#include "tests/controller/wood_berry_fixture.h"
#include "tests/support/malloc_counter.h"
#include "tools/modeling/plant_step_response.h"

namespace neurodmc::controller {
namespace {

using testing::kWoodBerrySampleTime;
using testing::WoodBerryPaper;

constexpr double kInf = std::numeric_limits<double>::infinity();

Dmc WoodBerryDmcWith(MoveLimits limits) {
  DmcTuning tuning{40, 5, Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(1.0, 1.0)};
  tuning.limits = std::move(limits);
  return Dmc(modeling::SampleStepResponse(WoodBerryPaper(), kWoodBerrySampleTime, 200), tuning);
}

MoveLimits InputLimits(double low, double high, double rate) {
  MoveLimits limits;
  limits.u_min = Eigen::Vector2d::Constant(low);
  limits.u_max = Eigen::Vector2d::Constant(high);
  limits.rate = Eigen::Vector2d::Constant(rate);
  return limits;
}

// A Wood-Berry loop on a perfect model: the plant gets U_c (no network), clipped at
// @p plant_low/high when given (a valve that stops).
struct Trace {
  Eigen::MatrixXd y, u;  // rows: samples
  int constrained = 0;
};

Trace RunLoop(Dmc& dmc, plant::TransferFunctionPlant& plant, const Eigen::VectorXd& r, int samples,
              double plant_low = -kInf, double plant_high = kInf) {
  DmcMoves moves = dmc.MakeMoves();
  Trace trace{Eigen::MatrixXd(samples, 2), Eigen::MatrixXd(samples, 2)};
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(1);
  for (int k = 0; k < samples; ++k) {
    EXPECT_EQ(dmc.Step(plant.output(), d, r, &moves), DmcStatus::kOk);
    trace.constrained += moves.constrained ? 1 : 0;
    const Eigen::VectorXd u = moves.u_dmc.cwiseMax(plant_low).cwiseMin(plant_high);
    trace.y.row(k) = plant.output().transpose();
    trace.u.row(k) = u.transpose();
    EXPECT_EQ(plant.Advance(u, d), plant::AdvanceStatus::kOk);
  }
  return trace;
}

TEST(ConstrainedDmcTest, WithNoLimitActiveTheProblemsSolutionIsTheGainsMove) {
  const Dmc plain = testing::WoodBerryDmc();
  MoveLimits wide = InputLimits(-1e6, 1e6, 1e6);
  wide.y_min = Eigen::Vector2d::Constant(-1e6);
  wide.y_max = Eigen::Vector2d::Constant(1e6);
  wide = wide.Completed(2, 2);
  ConstrainedMoves problem(plain.dynamic_matrix(), Eigen::Vector2d(1.0, 1.0),
                           Eigen::Vector2d(1.0, 1.0), wide, 2, 2);
  const Eigen::MatrixXd h = plain.dynamic_matrix().transpose() * plain.dynamic_matrix() +
                            Eigen::MatrixXd::Identity(10, 10);
  const Eigen::VectorXd eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(h).eigenvalues();
  const double condition = eigenvalues.maxCoeff() / eigenvalues.minCoeff();
  ASSERT_LT(condition, 1e7);
  double worst = 0.0;
  std::mt19937_64 random(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd e(80);
    for (Eigen::Index i = 0; i < e.size(); ++i) e[i] = normal(random);
    const Eigen::VectorXd gain_move = (plain.gain() * e).head(2);
    Eigen::VectorXd move(2);
    const ConstrainedMove solved =
        problem.Solve(e, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                      Eigen::Vector2d::Zero(), gain_move, move);
    ASSERT_EQ(solved.status, QpStatus::kOptimal);
    EXPECT_FALSE(solved.constrained);
    // Round-off: the gain comes from QR of [ΓA; Λ], the problem from Cholesky of H = 2(AᵀΓ²A
    // + Λ²), whose condition is the square of the other's: a difference of about ε·cond(H)
    // of the terms of the product K e (ε·cond ≈ 2.7e-11 here; measured: about 2e-12).
    const double scale = (plain.gain().cwiseAbs() * e.cwiseAbs()).head(2).maxCoeff();
    EXPECT_LT((move - gain_move).cwiseAbs().maxCoeff(), condition * 1e-15 * scale);
    worst = std::max(worst, (move - gain_move).cwiseAbs().maxCoeff() / scale);
  }
  std::printf("cond(H) %.3g, worst |QP − K e| / |terms| %.3g\n", condition, worst);
}

TEST(ConstrainedDmcTest, MvLimitsAndRatesHoldAtEverySample) {
  Dmc dmc = WoodBerryDmcWith(InputLimits(-0.08, 0.08, 0.02));
  plant::TransferFunctionPlant plant(WoodBerryPaper(), kWoodBerrySampleTime);
  const Trace trace = RunLoop(dmc, plant, Eigen::Vector2d(1.0, -0.5), 150);
  EXPECT_GT(trace.constrained, 10) << "the limits would not be tested";
  EXPECT_LE(trace.u.maxCoeff(), 0.08 + 1e-9);
  EXPECT_GE(trace.u.minCoeff(), -0.08 - 1e-9);
  double largest_move = trace.u.row(0).cwiseAbs().maxCoeff();
  for (int k = 1; k < trace.u.rows(); ++k) {
    largest_move =
        std::max(largest_move, (trace.u.row(k) - trace.u.row(k - 1)).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(largest_move, 0.02 + 1e-9);
}

TEST(ConstrainedDmcTest, ASoftCvLimitKeepsTheOutputLower) {
  MoveLimits cv;
  cv.y_min = Eigen::Vector2d(-kInf, -kInf);
  cv.y_max = Eigen::Vector2d(kInf, 0.003);  // x_B may not rise above 0.003
  Dmc limited = WoodBerryDmcWith(cv);
  Dmc free = testing::WoodBerryDmc();
  plant::TransferFunctionPlant a(WoodBerryPaper(), kWoodBerrySampleTime);
  plant::TransferFunctionPlant b(WoodBerryPaper(), kWoodBerrySampleTime);
  const Eigen::Vector2d r(1.0, 0.0);  // moving x_D pushes x_B up on its way
  const Trace with = RunLoop(limited, a, r, 200);
  const Trace without = RunLoop(free, b, r, 200);
  ASSERT_GT(without.y.col(1).maxCoeff(), 0.01) << "the unconstrained loop must overshoot";
  EXPECT_LT(with.y.col(1).maxCoeff(), 0.5 * without.y.col(1).maxCoeff());
  EXPECT_NEAR(with.y(199, 0), 1.0, 1e-3);  // and still tracks
}

// Samples after @p from until every CV stays within @p band of @p target.
int SettlingSamples(const Eigen::MatrixXd& y, int from, const Eigen::VectorXd& target,
                    double band) {
  int last_outside = from - 1;
  for (int k = from; k < y.rows(); ++k) {
    if ((y.row(k).transpose() - target).cwiseAbs().maxCoeff() > band) last_outside = k;
  }
  return last_outside + 1 - from;
}

// A set point that pins the MVs at their limits for 100 samples, then back to 0: the loop
// recovers as fast as an unconstrained one started from the same state. A DMC that does
// not know the limits (its valves clip) winds up and comes back much later.
TEST(ConstrainedDmcTest, NoWindupAfterALongSaturation) {
  const double high = 0.06;
  const Eigen::VectorXd zero = Eigen::Vector2d::Zero();
  Dmc qdmc = WoodBerryDmcWith(InputLimits(-high, high, kInf));
  plant::TransferFunctionPlant plant(WoodBerryPaper(), kWoodBerrySampleTime);
  const Trace saturated = RunLoop(qdmc, plant, Eigen::Vector2d(3.0, -1.5), 100);
  ASSERT_GT(saturated.constrained, 90);
  // From here: the same plant and the same record, with and without the limits.
  Dmc reference = testing::WoodBerryDmc();
  reference.Restore(qdmc.memory());
  plant::TransferFunctionPlant reference_plant = plant;
  const Trace back = RunLoop(qdmc, plant, zero, 200);
  const Trace reference_back = RunLoop(reference, reference_plant, zero, 200);
  const double band = 0.02 * saturated.y.row(99).cwiseAbs().maxCoeff();
  const int recovery = SettlingSamples(back.y, 0, zero, band);
  const int reference_recovery = SettlingSamples(reference_back.y, 0, zero, band);
  EXPECT_LE(recovery, 1.1 * reference_recovery + 1) << recovery << " vs " << reference_recovery;

  // The same saturation with the limits only in the valves.
  Dmc unaware = testing::WoodBerryDmc();
  plant::TransferFunctionPlant clipped(WoodBerryPaper(), kWoodBerrySampleTime);
  (void)RunLoop(unaware, clipped, Eigen::Vector2d(3.0, -1.5), 100, -high, high);
  const Trace wound = RunLoop(unaware, clipped, zero, 200, -high, high);
  EXPECT_GT(SettlingSamples(wound.y, 0, zero, band), 1.5 * reference_recovery)
      << "the test would not show windup";
}

TEST(ConstrainedDmcTest, TheConstrainedStepDoesNotAllocate) {
  if (!testing::MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  MoveLimits limits = InputLimits(-0.05, 0.05, 0.01);
  limits.y_max = Eigen::Vector2d(0.5, 0.5);
  Dmc dmc = WoodBerryDmcWith(limits);
  DmcMoves moves = dmc.MakeMoves();
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(1);
  ASSERT_EQ(dmc.Step(Eigen::Vector2d(0.1, 0.2), d, Eigen::Vector2d(1.0, 0.0), &moves),
            DmcStatus::kOk);
  testing::MallocCounter counter;
  for (int k = 0; k < 20; ++k) {
    (void)dmc.Step(Eigen::Vector2d(0.1 * k, 0.2), d, Eigen::Vector2d(1.0, 0.0), &moves);
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(ConstrainedDmcTest, BadLimitsAreRefused) {
  EXPECT_THROW(WoodBerryDmcWith(InputLimits(0.1, -0.1, 1.0)), std::invalid_argument);
  EXPECT_THROW(WoodBerryDmcWith(InputLimits(-0.1, 0.1, 0.0)), std::invalid_argument);
  MoveLimits wrong;
  wrong.u_min = Eigen::Vector3d::Zero();
  EXPECT_THROW(WoodBerryDmcWith(wrong), std::invalid_argument);
}

}  // namespace
}  // namespace neurodmc::controller
