#include "controller/dmc.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "plant/transfer_function_plant.h"
#include "tests/controller/wood_berry_fixture.h"
#include "tests/support/malloc_counter.h"
#include "tools/modeling/plant_step_response.h"

namespace neurodmc::controller {
namespace {

using modeling::SampleStepResponse;

using testing::kWoodBerrySampleTime;
using testing::WoodBerryPaper;

DmcTuning PaperTuning(bool feedforward = false) {
  return {40, 5, Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(1.0, 1.0), feedforward};
}

Dmc MakeDmc(int horizon = 300, DmcTuning tuning = PaperTuning()) {
  return Dmc(SampleStepResponse(WoodBerryPaper(), kWoodBerrySampleTime, horizon), tuning);
}

TEST(DmcTest, DynamicMatrixIsLowerBlockToeplitz) {
  const Dmc dmc = MakeDmc();
  const Eigen::MatrixXd& a = dmc.dynamic_matrix();
  ASSERT_EQ(a.rows(), 80);
  ASSERT_EQ(a.cols(), 10);
  EXPECT_EQ(a.block(0, 2, 2, 2), Eigen::Matrix2d::Zero());  // S_0 = 0 above the diagonal
  EXPECT_EQ(a.block(10, 4, 2, 2), dmc.model().input_step(4));
  EXPECT_EQ(a.block(78, 8, 2, 2), dmc.model().input_step(36));
}

// Eq. 8 written out literally, with an explicit inverse, is the independent truth.
TEST(DmcTest, GainMatchesDirectLeastSquaresSolution) {
  DmcTuning tuning = PaperTuning();
  tuning.output_weights = Eigen::Vector2d(1.0, 2.5);
  tuning.move_suppression = Eigen::Vector2d(0.3, 1.7);
  const Dmc dmc = MakeDmc(120, tuning);
  const Eigen::MatrixXd& a = dmc.dynamic_matrix();
  const Eigen::MatrixXd gamma = tuning.output_weights.replicate(40, 1).asDiagonal();
  const Eigen::MatrixXd lambda = tuning.move_suppression.replicate(5, 1).asDiagonal();
  const Eigen::MatrixXd direct =
      (a.transpose() * gamma.transpose() * gamma * a + lambda.transpose() * lambda).inverse() *
      a.transpose() * gamma.transpose() * gamma;
  EXPECT_TRUE(dmc.gain().isApprox(direct, 1e-10))
      << "max difference " << (dmc.gain() - direct).cwiseAbs().maxCoeff();
}

struct LoopTrace {
  double max_abs_delta_u_disturbance = 0.0;
  double max_abs_delta_u_model = 0.0;
  Eigen::VectorXd final_error;
  double ise = 0.0;
};

// Closes the loop on the exact plant (plant = model), with U = U_c.
LoopTrace RunLoop(Dmc& dmc, const Eigen::VectorXd& setpoint, const Eigen::VectorXd& disturbance,
                  int samples) {
  plant::TransferFunctionPlant plant(WoodBerryPaper(), kWoodBerrySampleTime);
  DmcMoves moves = dmc.MakeMoves();
  LoopTrace trace;
  for (int k = 0; k < samples; ++k) {
    EXPECT_EQ(dmc.Step(plant.output(), disturbance, setpoint, &moves), DmcStatus::kOk);
    trace.max_abs_delta_u_disturbance = std::max(trace.max_abs_delta_u_disturbance,
                                                 moves.delta_u_disturbance.cwiseAbs().maxCoeff());
    trace.max_abs_delta_u_model =
        std::max(trace.max_abs_delta_u_model, moves.delta_u_model.cwiseAbs().maxCoeff());
    trace.ise += (setpoint - plant.output()).squaredNorm();
    EXPECT_EQ(plant.Advance(moves.u_dmc, disturbance), plant::AdvanceStatus::kOk);
  }
  trace.final_error = setpoint - plant.output();
  return trace;
}

TEST(DmcTest, TracksSetPointWithZeroOffsetOnPerfectModel) {
  Dmc dmc = MakeDmc();
  const LoopTrace trace = RunLoop(dmc, Eigen::Vector2d(1.0, -0.5), Eigen::VectorXd::Zero(1), 300);
  EXPECT_LT(trace.final_error.cwiseAbs().maxCoeff(), 1e-9) << trace.final_error.transpose();
}

// With no disturbance and no mismatch, d(k) = Y(k) − Ŷ*(k) is round-off only, and so is
// ΔU_d — even while the set points move and ΔU_m is large.
TEST(DmcTest, DisturbanceMoveVanishesWithoutDisturbanceOrMismatch) {
  Dmc dmc = MakeDmc();
  const LoopTrace trace = RunLoop(dmc, Eigen::Vector2d(1.0, -0.5), Eigen::VectorXd::Zero(1), 300);
  EXPECT_GT(trace.max_abs_delta_u_model, 1e-2);
  EXPECT_LT(trace.max_abs_delta_u_disturbance, 1e-12);
}

TEST(DmcTest, DisturbanceMoveAnswersAnUnmodelledDisturbance) {
  Dmc dmc = MakeDmc();
  const LoopTrace trace =
      RunLoop(dmc, Eigen::Vector2d::Zero(), Eigen::VectorXd::Constant(1, 0.5), 300);
  EXPECT_GT(trace.max_abs_delta_u_disturbance, 1e-3);
  EXPECT_LT(trace.final_error.cwiseAbs().maxCoeff(), 1e-9);  // integral action through d(k)
}

// With the disturbance model in the prediction, the same disturbance is modelled: ΔU_d
// stays at round-off and the rejection is far better.
TEST(DmcTest, FeedforwardModelsTheMeasuredDisturbance) {
  Dmc feedback = MakeDmc();
  Dmc feedforward = MakeDmc(300, PaperTuning(true));
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.5);
  const LoopTrace fb = RunLoop(feedback, Eigen::Vector2d::Zero(), d, 300);
  const LoopTrace ff = RunLoop(feedforward, Eigen::Vector2d::Zero(), d, 300);
  EXPECT_LT(ff.max_abs_delta_u_disturbance, 1e-12);
  EXPECT_LT(ff.ise, 0.5 * fb.ise);
}

// Eq. 11: ΔU_c = K(e_m + e_d) = ΔU_m + ΔU_d, with e built here from Ŷ* independently.
TEST(DmcTest, SplitAddsUpToTheFullMove) {
  Dmc dmc = MakeDmc(120);
  DmcMoves moves = dmc.MakeMoves();
  for (int k = 0; k < 30; ++k) {
    const Eigen::Vector2d y(std::sin(0.3 * k), std::cos(0.2 * k));
    const Eigen::Vector2d r(0.5, -0.2);
    const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.1 * k);
    const Eigen::VectorXd free = dmc.free_response();
    ASSERT_EQ(dmc.Step(y, d, r, &moves), DmcStatus::kOk);
    // Each part on its own: the Dmc sums K's column blocks for what is the same at every i.
    Eigen::VectorXd e_m(80), e_d(80);
    for (int i = 0; i < 40; ++i) {
      e_m.segment(2 * i, 2) = r - free.segment(2 * (i + 1), 2);
      e_d.segment(2 * i, 2) = -(y - free.head(2));
    }
    const Eigen::VectorXd expected = (dmc.gain() * (e_m + e_d)).head(2);
    EXPECT_EQ(moves.delta_u_total, moves.delta_u_model + moves.delta_u_disturbance);
    EXPECT_TRUE(moves.delta_u_total.isApprox(expected, 1e-12));
    EXPECT_TRUE(moves.delta_u_model.isApprox((dmc.gain() * e_m).head(2), 1e-12));
    EXPECT_TRUE(moves.delta_u_disturbance.isApprox((dmc.gain() * e_d).head(2), 1e-12));
    EXPECT_TRUE(moves.disturbance_estimate.isApprox(y - free.head(2), 1e-15));
  }
}

TEST(DmcTest, BadInputChangesNothing) {
  Dmc dmc = MakeDmc(120);
  DmcMoves moves = dmc.MakeMoves();
  ASSERT_EQ(dmc.Step(Eigen::Vector2d(0.1, 0.2), Eigen::VectorXd::Zero(1), Eigen::Vector2d::Zero(),
                     &moves),
            DmcStatus::kOk);
  const Eigen::VectorXd free = dmc.free_response();
  const Eigen::VectorXd u = dmc.u_dmc();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(dmc.Step(Eigen::Vector2d(nan, 0.2), Eigen::VectorXd::Zero(1), Eigen::Vector2d::Zero(),
                     &moves),
            DmcStatus::kNonFiniteInput);
  EXPECT_EQ(
      dmc.Step(Eigen::Vector3d(0, 0, 0), Eigen::VectorXd::Zero(1), Eigen::Vector2d::Zero(), &moves),
      DmcStatus::kBadInputSize);
  EXPECT_EQ(dmc.free_response(), free);
  EXPECT_EQ(dmc.u_dmc(), u);
}

TEST(DmcTest, RejectsBadTuning) {
  const StepResponseModel model = SampleStepResponse(WoodBerryPaper(), 3.0, 60);
  EXPECT_THROW(Dmc(model, {40, 0, Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1)}),
               std::invalid_argument);
  EXPECT_THROW(Dmc(model, {40, 41, Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1)}),
               std::invalid_argument);
  EXPECT_THROW(Dmc(model, {61, 5, Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1)}),
               std::invalid_argument);
  EXPECT_THROW(Dmc(model, {40, 5, Eigen::Vector3d(1, 1, 1), Eigen::Vector2d(1, 1)}),
               std::invalid_argument);
  EXPECT_THROW(Dmc(model, {40, 5, Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1)}),
               std::invalid_argument);
  EXPECT_THROW(Dmc(model, {40, 5, Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1)}),
               std::invalid_argument);
}

TEST(DmcTest, StepDoesNotAllocate) {
  if (!testing::MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  Dmc dmc = MakeDmc(200, PaperTuning(true));
  DmcMoves moves = dmc.MakeMoves();
  const Eigen::VectorXd y = Eigen::Vector2d(0.1, -0.1);
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.2);
  const Eigen::VectorXd r = Eigen::Vector2d(0.0, 0.3);
  testing::MallocCounter counter;
  for (int k = 0; k < 20; ++k) ASSERT_EQ(dmc.Step(y, d, r, &moves), DmcStatus::kOk);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace neurodmc::controller
