#include "controller/neural_dmc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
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

// Found by tests/fuzz: finite readings so large that the square of the learner's error
// overflows published an infinite training error. Such a step does not learn.
TEST(NeuralDmcTest, AnOverflowingErrorIsNotLearnedFrom) {
  NeuralDmc neural(PaperDmc(), PaperLearner());
  ControlStep step = neural.MakeControlStep();
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.4);
  ASSERT_EQ(neural.Step(Eigen::Vector2d(0.1, 0.2), d, Eigen::Vector2d::Zero(), true, &step),
            DmcStatus::kOk);
  const std::vector<Eigen::MatrixXd> weights = neural.learner().network().weights();
  const Eigen::Vector2d huge(1e306, -1e306);
  ASSERT_EQ(neural.Step(huge, d, Eigen::Vector2d::Zero(), true, &step), DmcStatus::kOk);
  EXPECT_FALSE(std::isfinite(step.dmc.delta_u_disturbance.squaredNorm()))
      << "the error must overflow for this test to mean anything";
  EXPECT_FALSE(step.learning);
  EXPECT_EQ(step.training_error, 0.0);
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

// Whether two sets of weights are the same bytes (bit for bit, NaN and -0 included).
bool SameBytes(const std::vector<Eigen::MatrixXd>& a, const std::vector<Eigen::MatrixXd>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t l = 0; l < a.size(); ++l) {
    if (a[l].rows() != b[l].rows() || a[l].cols() != b[l].cols()) return false;
    if (std::memcmp(a[l].data(), b[l].data(), sizeof(double) * a[l].size()) != 0) return false;
  }
  return true;
}

// Sample k of a varying input, so that ΔU_d and the learning move.
struct Inputs {
  Eigen::VectorXd y, d, r;
};
Inputs InputsAt(int k) {
  return {Eigen::Vector2d(0.2 * std::sin(0.3 * k), -0.1 * std::cos(0.2 * k)),
          Eigen::VectorXd::Constant(1, 0.4 * std::sin(0.1 * k)), Eigen::Vector2d::Zero()};
}
void StepAt(NeuralDmc* neural, int k, bool learn, ControlStep* step) {
  const Inputs in = InputsAt(k);
  ASSERT_EQ(neural->Step(in.y, in.d, in.r, learn, step), DmcStatus::kOk);
}

// A NaN put into the weights mid-run: the next step rolls back to the last good weights (bit
// for bit), makes U_n again with them (so U stays finite), allocates nothing, and pauses
// learning; the network still contributes U_n. ResumeSupervisor() lets it learn again.
TEST(NeuralDmcTest, SupervisorRollsBackNonFiniteWeightsBeforeTheyReachThePlant) {
  learner::SupervisorSettings settings;
  settings.window = 10;
  NeuralDmc neural(PaperDmc(), PaperLearner(), settings);
  ASSERT_NE(neural.supervisor(), nullptr);
  const std::vector<Eigen::MatrixXd> initial = neural.learner().network().weights();
  ControlStep step = neural.MakeControlStep();
  int k = 0;
  for (; k < 25; ++k) {  // two windows pass: the last good weights are learned ones
    StepAt(&neural, k, true, &step);
    ASSERT_FALSE(step.rollback) << "sample " << k;
    ASSERT_TRUE(step.learning);
  }
  const learner::LearningSupervisor& supervisor = *neural.supervisor();
  ASSERT_EQ(supervisor.windows(), 2);
  ASSERT_GE(supervisor.last_good_window(), 1);
  const std::vector<Eigen::MatrixXd> good = supervisor.last_good_weights();
  EXPECT_FALSE(SameBytes(good, initial));
  EXPECT_FALSE(SameBytes(good, neural.learner().network().weights())) << "5 samples learned since";

  neural.mutable_learner().mutable_network().mutable_weights()[0](3, 2) =
      std::numeric_limits<double>::quiet_NaN();
  {
    const Inputs in = InputsAt(k++);
    testing::MallocCounter counter;
    ASSERT_EQ(neural.Step(in.y, in.d, in.r, true, &step), DmcStatus::kOk);
    if (testing::MallocCounter::supported()) {
      EXPECT_EQ(counter.count(), 0u) << "a rollback allocates nothing";
    }
  }
  EXPECT_TRUE(step.rollback);
  EXPECT_EQ(step.verdict.criterion, learner::SupervisorCriterion::kNonFiniteWeights);
  EXPECT_TRUE(step.u.allFinite());
  EXPECT_TRUE(step.u_network.allFinite());
  EXPECT_EQ(step.u, step.dmc.u_dmc + step.u_network);
  EXPECT_TRUE(SameBytes(neural.learner().network().weights(), good));
  // U_n(k) is the restored network's answer to this sample's BPP input.
  const learner::Mlp& network = neural.learner().network();
  learner::ForwardPass pass = network.MakeForwardPass();
  network.Forward(neural.learner().bpp().input(), &pass);
  EXPECT_EQ(step.u_network,
            neural.learner().spec().output_scale.cwiseProduct(pass.layer_outputs.back()));
  EXPECT_TRUE(neural.learning_paused());
  EXPECT_EQ(supervisor.triggers(), 1);

  // Paused: U_n still acts, with the restored weights, and nothing is learned.
  for (int i = 0; i < 5; ++i, ++k) {
    StepAt(&neural, k, true, &step);
    EXPECT_FALSE(step.rollback);
    EXPECT_FALSE(step.learning);
    EXPECT_EQ(step.training_error, 0.0);
    EXPECT_FALSE(step.u_network.isZero(1e-6));
    EXPECT_EQ(step.u, step.dmc.u_dmc + step.u_network);
  }
  EXPECT_TRUE(SameBytes(neural.learner().network().weights(), good));

  neural.ResumeSupervisor();  // the operator's LEARNING_ON
  EXPECT_FALSE(neural.learning_paused());
  StepAt(&neural, k++, true, &step);
  StepAt(&neural, k++, true, &step);
  EXPECT_TRUE(step.learning);
  EXPECT_GT(step.training_error, 0.0);
  EXPECT_FALSE(SameBytes(neural.learner().network().weights(), good));
  EXPECT_EQ(supervisor.triggers(), 1);
}

TEST(NeuralDmcTest, SupervisorCanBeDisabledAndNeedsALearner) {
  learner::SupervisorSettings off;
  off.enabled = false;
  EXPECT_EQ(NeuralDmc(PaperDmc(), PaperLearner(), off).supervisor(), nullptr);
  EXPECT_EQ(NeuralDmc(PaperDmc(), std::nullopt).supervisor(), nullptr);
  EXPECT_NE(NeuralDmc(PaperDmc(), PaperLearner()).supervisor(), nullptr) << "on by default";
  learner::SupervisorSettings bad;
  bad.window = 1;
  EXPECT_THROW(NeuralDmc(PaperDmc(), PaperLearner(), bad), std::invalid_argument);
}

// The learning watch judges the U_n the step applies, O = U_n / output_scale, over windows
// of learning steps: a network held at ±1 (large weights, η = 0) raises kOutputAtBound at
// the first window's end, once, with the MVs at their bound, in the step and in NeuralDmc.
TEST(NeuralDmcTest, TheWatchReportsAnOutputAtItsBoundInTheStep) {
  learner::Mlp network({4, 10, 2});
  network.InitializeRandom(1, 5.0);
  learner::LearnerSpec spec;
  spec.learning_rate = 0.0;
  spec.output_scale = Eigen::Vector2d(0.3, 0.3);
  learner::SupervisorSettings supervisor;
  supervisor.window = 4;  // the watch takes the supervisor's window
  NeuralDmc neural(PaperDmc(),
                   learner::DisturbanceErrorLearner(
                       std::move(network),
                       learner::Bpp({{0, 1, 2, 3}, Eigen::VectorXd::Constant(1, 0.5)}), spec),
                   supervisor);
  ASSERT_NE(neural.watch(), nullptr);
  EXPECT_EQ(neural.watch()->settings().window, 4);
  ControlStep step = neural.MakeControlStep();
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 2.0);
  int raised = 0;
  for (int k = 0; k < 12; ++k) {
    ASSERT_EQ(neural.Step(Eigen::Vector2d::Zero(), d, Eigen::Vector2d::Zero(), true, &step),
              DmcStatus::kOk);
    if (k < 3) {
      EXPECT_EQ(step.warnings, 0u) << "judged at the window's end";
    }
    raised += (step.watch_events.raised & learner::kOutputAtBound) != 0;
  }
  EXPECT_EQ(raised, 1) << "raised once, then in force";
  EXPECT_EQ(step.warnings, learner::kOutputAtBound);
  EXPECT_EQ(neural.learning_warnings(), learner::kOutputAtBound);
  EXPECT_TRUE(step.at_bound.any());
  EXPECT_TRUE((step.at_bound == neural.watch()->at_bound()).all());
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(step.at_bound[j], std::abs(step.u_network[j]) / 0.3 >= 0.95) << j;
  }
}

TEST(NeuralDmcTest, TheWatchCanBeDisabledAndNeedsALearner) {
  learner::WatchSettings off;
  off.enabled = false;
  EXPECT_EQ(NeuralDmc(PaperDmc(), PaperLearner(), {}, off).watch(), nullptr);
  EXPECT_EQ(NeuralDmc(PaperDmc(), std::nullopt).watch(), nullptr);
  EXPECT_EQ(NeuralDmc(PaperDmc(), std::nullopt).learning_warnings(), 0u);
  EXPECT_NE(NeuralDmc(PaperDmc(), PaperLearner()).watch(), nullptr) << "on by default";
  learner::WatchSettings bad;
  bad.bound = 1.5;
  EXPECT_THROW(NeuralDmc(PaperDmc(), PaperLearner(), {}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace neurodmc::controller
