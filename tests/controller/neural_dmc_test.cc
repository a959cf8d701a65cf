#include "controller/neural_dmc.h"

#include <gtest/gtest.h>

#include <limits>

#include "tests/controller/wood_berry_fixture.h"
#include "tests/support/malloc_counter.h"
#include "tools/modeling/plant_step_response.h"

namespace neurodmc::controller {
namespace {

using modeling::SampleStepResponse;

using testing::kWoodBerrySampleTime;
using testing::WoodBerryPaper;

Dmc PaperDmc() {
  return Dmc(SampleStepResponse(WoodBerryPaper(), kWoodBerrySampleTime, 200),
             {40, 5, Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(1.0, 1.0)});
}

learner::DisturbanceErrorLearner PaperLearner() {
  learner::Mlp network({4, 10, 2});
  network.InitializeRandom(1, 0.3);  // large enough that U_n is visibly non-zero
  learner::Bpp bpp({{0, 1, 2, 3}, Eigen::VectorXd::Constant(1, 0.5)});
  return learner::DisturbanceErrorLearner(std::move(network), std::move(bpp),
                                          {0.01, Eigen::Vector2d(0.3, 0.3)});
}

TEST(NeuralDmcTest, WithoutLearnerItIsPlainDmc) {
  NeuralDmc neural(PaperDmc(), std::nullopt);
  Dmc plain = PaperDmc();
  ControlStep step = neural.MakeControlStep();
  DmcMoves moves = plain.MakeMoves();
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector2d y(0.01 * k, -0.02 * k);
    const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.1);
    ASSERT_EQ(neural.Step(y, d, Eigen::Vector2d::Zero(), true, &step), DmcStatus::kOk);
    ASSERT_EQ(plain.Step(y, d, Eigen::Vector2d::Zero(), &moves), DmcStatus::kOk);
    EXPECT_EQ(step.u, moves.u_dmc);
    EXPECT_TRUE(step.u_network.isZero(0.0));
  }
}

TEST(NeuralDmcTest, AppliesDmcPlusNetworkAndLearnsFromDeltaUd) {
  NeuralDmc neural(PaperDmc(), PaperLearner());
  ControlStep step = neural.MakeControlStep();
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.4);
  const std::vector<Eigen::MatrixXd> before = neural.learner().network().weights();
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(neural.Step(Eigen::Vector2d(0.1, 0.2), d, Eigen::Vector2d::Zero(), false, &step),
              DmcStatus::kOk);
    EXPECT_EQ(step.u, step.dmc.u_dmc + step.u_network);
  }
  EXPECT_FALSE(step.u_network.isZero(1e-6));
  EXPECT_EQ(neural.learner().network().weights(), before);  // learning off
  ASSERT_EQ(neural.Step(Eigen::Vector2d(0.1, 0.2), d, Eigen::Vector2d::Zero(), true, &step),
            DmcStatus::kOk);
  EXPECT_GT(step.training_error, 0.0);
  EXPECT_NE(neural.learner().network().weights(), before);
}

TEST(NeuralDmcTest, BadMeasurementChangesNothing) {
  NeuralDmc neural(PaperDmc(), PaperLearner());
  ControlStep step = neural.MakeControlStep();
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.4);
  ASSERT_EQ(neural.Step(Eigen::Vector2d(0.1, 0.2), d, Eigen::Vector2d::Zero(), true, &step),
            DmcStatus::kOk);
  const Eigen::VectorXd free = neural.dmc().free_response();
  const std::vector<Eigen::MatrixXd> weights = neural.learner().network().weights();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(neural.Step(Eigen::Vector2d(nan, 0.2), d, Eigen::Vector2d::Zero(), true, &step),
            DmcStatus::kNonFiniteInput);
  EXPECT_EQ(neural.dmc().free_response(), free);
  EXPECT_EQ(neural.learner().network().weights(), weights);
}

TEST(NeuralDmcTest, RejectsLearnerOfWrongShape) {
  learner::Mlp network({4, 10, 3});
  learner::DisturbanceErrorLearner three_outputs(
      std::move(network), learner::Bpp({{0, 1, 2, 3}, Eigen::VectorXd::Constant(1, 0.5)}),
      {0.01, Eigen::Vector3d(1, 1, 1)});
  EXPECT_THROW(NeuralDmc(PaperDmc(), std::move(three_outputs)), std::invalid_argument);
}

// One Wood-Berry control step — DMC with the split, one learning step and the network's
// forward pass — allocates nothing.
TEST(NeuralDmcTest, ControlStepDoesNotAllocate) {
  if (!testing::MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  NeuralDmc neural(PaperDmc(), PaperLearner());
  ControlStep step = neural.MakeControlStep();
  const Eigen::VectorXd y = Eigen::Vector2d(0.1, -0.1);
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.2);
  const Eigen::VectorXd r = Eigen::Vector2d::Zero();
  ASSERT_EQ(neural.Step(y, d, r, true, &step), DmcStatus::kOk);
  testing::MallocCounter counter;
  for (int k = 0; k < 20; ++k) ASSERT_EQ(neural.Step(y, d, r, true, &step), DmcStatus::kOk);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace neurodmc::controller
