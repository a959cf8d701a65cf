// The DMC's gain for a path that loses controls: the plain K without loss, the minimiser of
// the expected cost over every pattern of lost controls (counted out on a small problem), and
// a Wood-Berry loop whose controls are lost in runs, which the plain K makes ring and the
// node (planning for the loss it sees) does not.
#include "controller/hold_aware_gain.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>

#include "controller/controller_node.h"
#include "plant/transfer_function_plant.h"
#include "tests/controller/wood_berry_fixture.h"

namespace neurodmc::controller {
namespace {

using testing::kWoodBerrySampleTime;
using testing::WoodBerryPaper;

TEST(HoldAwareGainTest, WithoutLossItIsThePlainGain) {
  const Dmc dmc = testing::WoodBerryDmc();
  const Eigen::MatrixXd gain = HoldAwareGain(dmc.model(), dmc.tuning(), 0.0);
  EXPECT_LT((gain - dmc.gain()).cwiseAbs().maxCoeff(), 1e-9 * dmc.gain().cwiseAbs().maxCoeff());
  EXPECT_THROW(HoldAwareGain(dmc.model(), dmc.tuning(), 1.0), std::invalid_argument);
  EXPECT_THROW(HoldAwareGain(dmc.model(), dmc.tuning(), -0.1), std::invalid_argument);
}

// Every pattern of arrivals over the P samples of a small problem (P = 6, N = 3), each with
// its probability: move m reaches the plant at the first arrival at or after m. The expected
// cost's normal equations, summed pattern by pattern, give the same gain.
TEST(HoldAwareGainTest, ItMinimisesTheExpectedCostOverEveryPatternOfLostControls) {
  const StepResponseModel model =
      modeling::SampleStepResponse(WoodBerryPaper(), kWoodBerrySampleTime, 30);
  const DmcTuning tuning{6, 3, Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(0.5, 1.5)};
  const int p = 6, n = 3, ny = 2, nu = 2;
  for (const double loss : {0.2, 0.5}) {
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n * nu, n * nu);
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n * nu, p * ny);
    const Eigen::VectorXd gamma2 = tuning.output_weights.array().square().replicate(p, 1);
    for (int arrivals = 0; arrivals < (1 << p); ++arrivals) {
      double weight = 1.0;
      for (int t = 0; t < p; ++t) weight *= (arrivals >> t) & 1 ? 1.0 - loss : loss;
      Eigen::MatrixXd a = Eigen::MatrixXd::Zero(p * ny, n * nu);
      for (int m = 0; m < n; ++m) {
        int at = m;
        while (at < p && !((arrivals >> at) & 1)) ++at;
        for (int i = at; i < p; ++i) a.block(i * ny, m * nu, ny, nu) = model.input_step(i - at + 1);
      }
      h += weight * a.transpose() * gamma2.asDiagonal() * a;
      g += weight * a.transpose() * gamma2.asDiagonal();
    }
    h.diagonal() += tuning.move_suppression.array().square().replicate(n, 1).matrix();
    const Eigen::MatrixXd expected = h.ldlt().solve(g);
    const Eigen::MatrixXd gain = HoldAwareGain(model, tuning, loss);
    EXPECT_LT((gain - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff())
        << "loss " << loss;
  }
}

// A Wood-Berry loop on a perfect model, in process: the feed steps by −0.7 at sample 20, and
// with @p lossy, from there about half the samples never reach the controller (the plant
// holds the MVs it has), in runs of one to eight, seeded. Readback keeps the record exact
// either way; what differs is the first move held over a run.
struct BurstRun {
  double ise = 0.0;  // T · Σ ‖y − r‖² (r = 0)
  double control_loss = 0.0;
};

BurstRun RunLossyBursts(bool lossy) {
  ControllerNode node(testing::WoodBerryNeuralDmc(false), false);
  plant::TransferFunctionPlant plant(WoodBerryPaper(), kWoodBerrySampleTime);
  std::mt19937_64 random(5);
  std::uniform_int_distribution<int> run_length(1, 8);
  std::bernoulli_distribution lose(0.3);
  Eigen::VectorXd applied = Eigen::VectorXd::Zero(2);
  BurstRun run;
  int lost_left = 0;
  for (int k = 0; k < 300 && run.ise < 1e6; ++k) {
    const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, k < 20 ? 0.0 : -0.7);
    const Eigen::VectorXd y = plant.output();
    run.ise += kWoodBerrySampleTime * y.squaredNorm();
    if (lossy && k >= 20 && lost_left == 0 && lose(random)) lost_left = run_length(random);
    if (lost_left > 0) {
      --lost_left;  // the sample never reaches the controller: the MVs stay
    } else {
      node.OnDisturbance(static_cast<std::uint64_t>(k), d);
      const auto out =
          node.OnMeasurement(static_cast<std::uint64_t>(k), k * kWoodBerrySampleTime, y, applied);
      EXPECT_TRUE(out && out->stepped) << k;
      applied = *out->u;
    }
    EXPECT_EQ(plant.Advance(applied, d), plant::AdvanceStatus::kOk);
  }
  run.control_loss = node.control_loss();
  return run;
}

TEST(HoldAwareGainTest, ALoopWhoseControlsAreLostInRunsStaysNearTheCleanOne) {
  const BurstRun clean = RunLossyBursts(false);
  const BurstRun lossy = RunLossyBursts(true);
  std::cout << "ISE: clean " << clean.ise << ", lossy " << lossy.ise << " (loss seen "
            << lossy.control_loss << ")\n";
  EXPECT_EQ(clean.control_loss, 0.0);
  EXPECT_GT(lossy.control_loss, 0.2);
  // Measured: clean 20.3, lossy 48.4; planning with the plain K, the lossy loop rang up to
  // an ISE of 6164 (the first move of each plan held over a run, then a larger one back).
  EXPECT_LT(lossy.ise, 5.0 * clean.ise);
}

}  // namespace
}  // namespace neurodmc::controller
