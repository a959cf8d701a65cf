// Applied-MV readback: the DMC's record of past moves takes what the plant applied, so that
// held, clipped or overridden controls do not corrupt the prediction (or the learning signal).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "controller/controller_node.h"
#include "controller/dmc.h"
#include "plant/transfer_function_plant.h"
#include "tests/controller/wood_berry_fixture.h"
#include "tests/support/malloc_counter.h"

namespace neurodmc::controller {
namespace {

using testing::kWoodBerrySampleTime;
using testing::WoodBerryPaper;

// The free response from first principles: Ŷ*(k+i) = Σ_j S_{k+i−j} ΔU(j) over the moves made
// at samples j < k (S saturating at the model horizon), from rest.
Eigen::VectorXd Convolve(const StepResponseModel& model, const std::vector<Eigen::VectorXd>& moves,
                         int points) {
  const int ny = model.num_outputs();
  const int k = static_cast<int>(moves.size());
  Eigen::VectorXd free = Eigen::VectorXd::Zero(points * ny);
  for (int i = 0; i < points; ++i) {
    for (int j = 0; j < k; ++j) {
      const int age = std::min(k + i - j, model.horizon);
      free.segment(i * ny, ny) += model.input_step(age) * moves[static_cast<std::size_t>(j)];
    }
  }
  return free;
}

TEST(ReadbackTest, CorrectedRecordIsTheConvolutionOfTheAppliedMoves) {
  Dmc dmc = testing::WoodBerryDmc();
  DmcMoves moves = dmc.MakeMoves();
  std::mt19937_64 random(7);
  std::normal_distribution<double> normal(0.0, 0.3);
  std::vector<Eigen::VectorXd> applied;
  Eigen::VectorXd u_applied = Eigen::VectorXd::Zero(2);
  for (int k = 0; k < 60; ++k) {
    const Eigen::Vector2d y(normal(random), normal(random));
    if (k % 5 == 4) {  // manual: no move of the DMC's own, the operator's readback follows
      ASSERT_EQ(dmc.Idle(Eigen::VectorXd::Zero(1)), DmcStatus::kOk);
      applied.push_back(Eigen::VectorXd::Zero(2));
    } else {
      ASSERT_EQ(dmc.Step(y, Eigen::VectorXd::Zero(1), Eigen::Vector2d(1.0, -0.5), &moves),
                DmcStatus::kOk);
      applied.push_back(moves.delta_u_total);
    }
    // Every third move is not what was computed (held, clipped, overridden).
    if (k % 3 == 0) {
      const Eigen::Vector2d correction(normal(random), normal(random));
      ASSERT_TRUE(dmc.CorrectLastMove(correction));
      applied.back() += correction;
    }
    u_applied += applied.back();
  }
  const StepResponseModel& model = dmc.model();
  const int points = model.horizon + 1;
  const Eigen::VectorXd expected = Convolve(model, applied, points);
  EXPECT_LT((dmc.free_response() - expected).cwiseAbs().maxCoeff(),
            1e-10 * std::max(1.0, expected.cwiseAbs().maxCoeff()));
  EXPECT_LT((dmc.u_dmc() - u_applied).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_FALSE(dmc.CorrectLastMove(Eigen::VectorXd::Zero(3)));
  EXPECT_FALSE(dmc.CorrectLastMove(Eigen::Vector2d(NAN, 0.0)));
}

// A Wood-Berry loop on a perfect model whose plant keeps the previous control on a share of
// the samples: what comes back as d̂ is only the prediction's error.
struct LossyLoop {
  double max_abs_estimate = 0.0;  // max |d̂| over the run
  std::uint64_t held = 0;         // samples the plant held on purpose
  NodeCounters counters;
};

LossyLoop RunLossyLoop(bool readback, double hold_share, int samples = 200) {
  ControllerNode node(testing::WoodBerryNeuralDmc(false), false);
  plant::TransferFunctionPlant plant(WoodBerryPaper(), kWoodBerrySampleTime);
  node.OnSetPoint(Eigen::Vector2d(1.0, -0.5));
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Eigen::VectorXd applied = Eigen::VectorXd::Zero(2);
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(1);
  LossyLoop loop;
  for (int k = 0; k < samples; ++k) {
    node.OnDisturbance(static_cast<std::uint64_t>(k), d);
    const auto out = node.OnMeasurement(static_cast<std::uint64_t>(k), k * kWoodBerrySampleTime,
                                        plant.output(), readback ? applied : Eigen::VectorXd());
    EXPECT_TRUE(out && out->stepped);
    loop.max_abs_estimate =
        std::max(loop.max_abs_estimate, out->step->dmc.disturbance_estimate.cwiseAbs().maxCoeff());
    if (uniform(random) < hold_share && k > 0) {
      ++loop.held;  // the plant keeps what it had
    } else {
      applied = *out->u;
    }
    EXPECT_EQ(plant.Advance(applied, d), plant::AdvanceStatus::kOk);
  }
  loop.counters = node.counters();
  return loop;
}

TEST(ReadbackTest, HeldControlsDoNotCorruptThePredictionWithReadback) {
  const LossyLoop with = RunLossyLoop(true, 0.1);
  const LossyLoop without = RunLossyLoop(false, 0.1);
  ASSERT_GT(with.held, 10u);
  EXPECT_LT(with.max_abs_estimate, 1e-9);  // the prediction stays exact
  EXPECT_GT(without.max_abs_estimate, 1e-2) << "the test would not show what readback buys";
  // A hold of a control equal to the one before is not visible: at most the holds.
  EXPECT_LE(with.counters.held, with.held);
  EXPECT_GT(with.counters.held, with.held / 2);
  EXPECT_EQ(with.counters.overridden, 0u);
  EXPECT_EQ(without.counters.held + without.counters.overridden, 0u);
}

// An operator takes the loop to manual at sample 20, ramps the valves for 20 samples and
// leaves them for 20 more; the loop returns to auto at sample 60, its set point where the
// plant is.
struct ManualSpell {
  double max_abs_estimate = 0.0;  // max |d̂|, auto samples only
  Eigen::VectorXd jump;           // first auto MVs − the operator's last ones
  NodeCounters counters;
};

ManualSpell RunManualSpell(bool readback) {
  ControllerNode node(testing::WoodBerryNeuralDmc(false), false);
  plant::TransferFunctionPlant plant(WoodBerryPaper(), kWoodBerrySampleTime);
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(1);
  Eigen::VectorXd applied = Eigen::VectorXd::Zero(2);
  ManualSpell spell;
  for (int k = 0; k < 100; ++k) {
    node.set_auto(k < 20 || k >= 60);
    if (k == 60) node.OnSetPoint(plant.output());
    node.OnDisturbance(static_cast<std::uint64_t>(k), d);
    const auto out = node.OnMeasurement(static_cast<std::uint64_t>(k), k * kWoodBerrySampleTime,
                                        plant.output(), readback ? applied : Eigen::VectorXd());
    EXPECT_TRUE(out.has_value());
    if (node.automatic()) {
      spell.max_abs_estimate = std::max(spell.max_abs_estimate,
                                        out->step->dmc.disturbance_estimate.cwiseAbs().maxCoeff());
    }
    if (k == 60) spell.jump = *out->u - applied;
    const double ramp = std::min(k - 19, 20);
    applied = node.automatic() ? *out->u : Eigen::VectorXd(Eigen::Vector2d(0.1, -0.05) * ramp);
    EXPECT_EQ(plant.Advance(applied, d), plant::AdvanceStatus::kOk);
  }
  spell.counters = node.counters();
  return spell;
}

TEST(ReadbackTest, ManualTracksTheAppliedMvsAndTheReturnToAutoIsBumpless) {
  const ManualSpell with = RunManualSpell(true);
  const ManualSpell without = RunManualSpell(false);
  EXPECT_LT(with.max_abs_estimate, 1e-9);  // the record followed the operator's moves
  // The operator moved the MVs by 2 and 1: with readback auto starts from there.
  EXPECT_LT(with.jump.cwiseAbs().maxCoeff(), 0.05) << with.jump.transpose();
  EXPECT_GT(without.jump.cwiseAbs().maxCoeff(), 0.5) << "the test would not show the bump";
  EXPECT_EQ(with.counters.overridden, 20u);  // the ramp's samples: each readback moved
}

TEST(ReadbackTest, CaptureTakesTheInputsFromTheFirstReadback) {
  OperatingPoint point = OperatingPoint::Zero(2, 2, 1);
  point.capture_inputs = true;
  ControllerNode node(testing::WoodBerryNeuralDmc(false), false, point);
  node.OnDisturbance(0, Eigen::VectorXd::Zero(1));
  const auto refused = node.OnMeasurement(0, 0.0, Eigen::Vector2d::Zero());
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->rejection, Rejection::kNoReadback);
  node.OnDisturbance(1, Eigen::VectorXd::Zero(1));
  const auto first = node.OnMeasurement(1, 3.0, Eigen::Vector2d::Zero(), Eigen::Vector2d(1.9, 1.7));
  ASSERT_TRUE(first && first->stepped);
  EXPECT_EQ(node.operating_point().inputs, Eigen::Vector2d(1.9, 1.7));
  EXPECT_TRUE(first->u->isApprox(Eigen::Vector2d(1.9, 1.7), 1e-12)) << "at rest: no move";
}

TEST(ReadbackTest, AReadbackOfTheWrongSizeOrNotFiniteIsRejected) {
  ControllerNode node(testing::WoodBerryNeuralDmc(false), false);
  node.OnDisturbance(0, Eigen::VectorXd::Zero(1));
  EXPECT_EQ(node.OnMeasurement(0, 0.0, Eigen::Vector2d::Zero(), Eigen::Vector3d::Zero())->rejection,
            Rejection::kWrongLength);
  EXPECT_EQ(
      node.OnMeasurement(0, 0.0, Eigen::Vector2d::Zero(), Eigen::Vector2d(INFINITY, 0))->rejection,
      Rejection::kNonFinite);
}

TEST(ReadbackTest, ANetworkThatLearnsSkipsTheSamplesAfterAHeldControl) {
  ControllerNode node(testing::WoodBerryNeuralDmc(true), true);
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.5);
  Eigen::VectorXd applied = Eigen::VectorXd::Zero(2);
  int learned = 0, after_hold_learned = 0;
  bool held_last = false;
  for (int k = 0; k < 40; ++k) {
    node.OnDisturbance(static_cast<std::uint64_t>(k), d);
    const auto out = node.OnMeasurement(static_cast<std::uint64_t>(k), k * 3.0,
                                        Eigen::Vector2d(0.01 * k, 0.0), applied);
    ASSERT_TRUE(out && out->stepped);
    const bool learned_now = out->step->training_error > 0.0;
    learned += learned_now ? 1 : 0;
    if (held_last && learned_now) ++after_hold_learned;
    held_last = k % 4 == 1;
    if (!held_last) applied = *out->u;
  }
  EXPECT_GT(learned, 20);
  EXPECT_EQ(after_hold_learned, 0);
}

TEST(ReadbackTest, ReadbackDoesNotAllocate) {
  if (!testing::MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  ControllerNode node(testing::WoodBerryNeuralDmc(true), true);
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(1);
  const Eigen::VectorXd y = Eigen::Vector2d(0.1, 0.2);
  Eigen::VectorXd applied = Eigen::Vector2d(0.3, -0.1);
  node.OnDisturbance(0, d);
  (void)node.OnMeasurement(0, 0.0, y, applied);
  testing::MallocCounter counter;
  for (std::uint64_t k = 1; k < 20; ++k) {
    node.set_auto(k % 7 != 0);
    node.OnDisturbance(k, d);
    (void)node.OnMeasurement(k, 3.0 * static_cast<double>(k), y, applied);
    applied[0] += 0.01;
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace neurodmc::controller
