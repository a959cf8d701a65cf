#include "learner/disturbance_error_learner.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/malloc_counter.h"

namespace neurodmc::learner {
namespace {

using neurodmc::testing::MallocCounter;

// The Wood-Berry arrangement: one disturbance, D(k − n) for n = 0..3, a 4-10-2 network.
Bpp MakeBpp(double scale = 2.0) {
  BppSpec spec;
  spec.delays = {0, 1, 2, 3};
  spec.disturbance_scale = Eigen::VectorXd::Constant(1, scale);
  return Bpp(spec);
}

Mlp MakeNet(std::uint64_t seed, double scale) {
  Mlp net({4, 10, 2});
  net.InitializeRandom(seed, scale);
  return net;
}

LearnerSpec MakeSpec(double learning_rate, Eigen::VectorXd output_scale) {
  LearnerSpec spec;
  spec.learning_rate = learning_rate;
  spec.output_scale = std::move(output_scale);
  return spec;
}

void ExpectInvalid(Mlp net, Bpp bpp, LearnerSpec spec, const std::string& fragment) {
  try {
    DisturbanceErrorLearner learner(std::move(net), std::move(bpp), std::move(spec));
    FAIL() << "expected std::invalid_argument containing '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

bool SameWeights(const Mlp& a, const Mlp& b) {
  if (a.weights().size() != b.weights().size()) return false;
  for (std::size_t l = 0; l < a.weights().size(); ++l) {
    if (a.weights()[l] != b.weights()[l]) return false;
  }
  return true;
}

Eigen::VectorXd Disturbance(double value) { return Eigen::VectorXd::Constant(1, value); }

TEST(DisturbanceErrorLearnerTest, RejectsMismatchedSizesAndBadSpec) {
  const Eigen::Vector2d scale(1.0, 1.0);
  ExpectInvalid(Mlp({3, 10, 2}), MakeBpp(), MakeSpec(0.1, scale), "takes 3");
  ExpectInvalid(MakeNet(1, 0.1), MakeBpp(), MakeSpec(0.1, Eigen::Vector3d(1, 1, 1)),
                "output_scale has 3 entries but the network has 2 outputs");
  ExpectInvalid(MakeNet(1, 0.1), MakeBpp(), MakeSpec(0.1, Eigen::Vector2d(1.0, 0.0)),
                "output_scale[1]");
  ExpectInvalid(MakeNet(1, 0.1), MakeBpp(), MakeSpec(-0.1, scale), "learning_rate");
}

TEST(DisturbanceErrorLearnerTest, OutputIsScaledNetworkOutput) {
  const Eigen::Vector2d output_scale(0.5, 3.0);
  const Mlp net = MakeNet(3, 0.5);
  DisturbanceErrorLearner learner(net, MakeBpp(2.0), MakeSpec(0.1, output_scale));
  Eigen::Vector2d u;
  learner.Step(Disturbance(1.0), Eigen::Vector2d::Zero(), false, u);
  learner.Step(Disturbance(-3.0), Eigen::Vector2d::Zero(), false, u);
  // Input (−3/2, 1/2, 0, 0) by the BPP's ordering.
  ForwardPass pass = net.MakeForwardPass();
  net.Forward(Eigen::Vector4d(-1.5, 0.5, 0.0, 0.0), &pass);
  const Eigen::Vector2d expected = output_scale.cwiseProduct(pass.layer_outputs.back());
  EXPECT_EQ(u, expected);
  EXPECT_GT(u.norm(), 1e-3);
}

TEST(DisturbanceErrorLearnerTest, LearnFalseLeavesWeightsUnchanged) {
  const Mlp net = MakeNet(4, 0.5);
  DisturbanceErrorLearner learner(net, MakeBpp(), MakeSpec(0.5, Eigen::Vector2d(1.0, 1.0)));
  Eigen::Vector2d u;
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(learner.Step(Disturbance(0.1 * k), Eigen::Vector2d(0.3, -0.4), false, u), 0.0);
  }
  EXPECT_TRUE(SameWeights(learner.network(), net));
}

TEST(DisturbanceErrorLearnerTest, FirstStepDoesNotLearn) {
  const Mlp net = MakeNet(5, 0.5);
  DisturbanceErrorLearner learner(net, MakeBpp(), MakeSpec(0.5, Eigen::Vector2d(1.0, 1.0)));
  Eigen::Vector2d u;
  EXPECT_EQ(learner.Step(Disturbance(1.0), Eigen::Vector2d(0.3, -0.4), true, u), 0.0);
  EXPECT_TRUE(SameWeights(learner.network(), net));
  // The second one does.
  EXPECT_GT(learner.Step(Disturbance(1.0), Eigen::Vector2d(0.3, -0.4), true, u), 0.0);
  EXPECT_FALSE(SameWeights(learner.network(), net));
}

// Eqs. 12-13 train on the pass that produced U_n(k−1). Here D changes between the two
// samples, so the pass of D(k) would give a clearly different weight change.
TEST(DisturbanceErrorLearnerTest, UpdateUsesThePreviousPass) {
  const double eta = 0.2;
  const Eigen::Vector2d output_scale(0.5, 0.8);
  const Eigen::Vector2d delta_u_d(0.2, -0.1);
  const Mlp initial = MakeNet(6, 0.6);
  DisturbanceErrorLearner learner(initial, MakeBpp(2.0), MakeSpec(eta, output_scale));
  Eigen::Vector2d u;
  learner.Step(Disturbance(1.5), Eigen::Vector2d::Zero(), true, u);
  const double squared = learner.Step(Disturbance(-3.0), delta_u_d, true, u);

  // The error in network units, and its squared norm as the return value.
  const Eigen::Vector2d e = delta_u_d.cwiseQuotient(output_scale);
  EXPECT_DOUBLE_EQ(squared, e.squaredNorm());

  // Manual Eqs. 1-4 for a 4-10-2 net without bias, written out with plain Eigen.
  const auto manual_update = [&](const Eigen::Vector4d& x) {
    const Eigen::MatrixXd& w0 = initial.weights()[0];
    const Eigen::MatrixXd& w1 = initial.weights()[1];
    const Eigen::VectorXd h = (w0 * x).array().tanh().matrix();
    const Eigen::VectorXd o = (w1 * h).array().tanh().matrix();
    const Eigen::VectorXd delta_out = e.array() * (1.0 - o.array().square());
    const Eigen::VectorXd delta_hidden =
        (w1.transpose() * delta_out).array() * (1.0 - h.array().square());
    return std::vector<Eigen::MatrixXd>{w0 + eta * delta_hidden * x.transpose(),
                                        w1 + eta * delta_out * h.transpose()};
  };
  // BPP inputs, scale 2: D(1) = 1.5 gives (0.75, 0, 0, 0); D(2) = −3 gives (−1.5, 0.75, 0, 0).
  const std::vector<Eigen::MatrixXd> with_previous = manual_update(Eigen::Vector4d(0.75, 0, 0, 0));
  const std::vector<Eigen::MatrixXd> with_current =
      manual_update(Eigen::Vector4d(-1.5, 0.75, 0, 0));
  const std::vector<Eigen::MatrixXd>& learned = learner.network().weights();
  double distance_to_current = 0.0;
  for (std::size_t l = 0; l < 2; ++l) {
    EXPECT_LT((learned[l] - with_previous[l]).cwiseAbs().maxCoeff(), 1e-15) << "layer " << l;
    distance_to_current += (learned[l] - with_current[l]).norm();
  }
  // The two candidates are far apart compared with the 1e-15 agreement above.
  EXPECT_GT(distance_to_current, 1e-3);

  // And U_n(k) comes from the updated weights and the current input.
  Mlp updated = initial;
  updated.mutable_weights() = with_previous;
  ForwardPass pass = updated.MakeForwardPass();
  updated.Forward(Eigen::Vector4d(-1.5, 0.75, 0, 0), &pass);
  EXPECT_LT((u - output_scale.cwiseProduct(pass.layer_outputs.back())).cwiseAbs().maxCoeff(),
            1e-15);
}

// With ΔU_d(k) = U* − U_n(k−1), the ideal DMC correction toward a constant feedforward U*,
// repeated learning drives the error toward zero.
TEST(DisturbanceErrorLearnerTest, ErrorShrinksTowardConstantTarget) {
  const Eigen::Vector2d output_scale(0.5, 0.5);
  const Eigen::Vector2d target(0.3, -0.2);
  DisturbanceErrorLearner learner(MakeNet(7, 0.05), MakeBpp(1.0), MakeSpec(0.1, output_scale));
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  std::vector<double> errors;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector2d delta_u_d = target - u;
    errors.push_back(learner.Step(Disturbance(0.8), delta_u_d, true, u));
  }
  EXPECT_EQ(errors[0], 0.0);  // nothing to learn from on the first sample
  const double first = errors[1];
  EXPECT_GT(first, 0.1);  // ≈ ‖U*/0.5‖² = 0.52 with U_n ≈ 0
  EXPECT_LT(errors[300], 0.5 * first);
  EXPECT_LT(errors[1000], errors[300]);
  EXPECT_LT(errors.back(), 1e-6 * first);
  EXPECT_LT((u - target).norm(), 1e-3);
}

TEST(DisturbanceErrorLearnerTest, ResetForgetsThePreviousPassAndHistory) {
  const Mlp net = MakeNet(8, 0.5);
  DisturbanceErrorLearner learner(net, MakeBpp(1.0), MakeSpec(0.3, Eigen::Vector2d(1.0, 1.0)));
  Eigen::Vector2d u;
  learner.Step(Disturbance(2.0), Eigen::Vector2d::Zero(), false, u);
  learner.Step(Disturbance(-1.0), Eigen::Vector2d::Zero(), false, u);
  learner.Reset();
  EXPECT_TRUE(learner.bpp().input().isZero(0.0));
  // No previous pass after Reset, so no learning on the next sample.
  EXPECT_EQ(learner.Step(Disturbance(0.5), Eigen::Vector2d(1.0, 1.0), true, u), 0.0);
  EXPECT_TRUE(SameWeights(learner.network(), net));
  EXPECT_EQ(learner.bpp().input(), Eigen::Vector4d(0.5, 0.0, 0.0, 0.0));
}

TEST(DisturbanceErrorLearnerTest, StepDoesNotAllocate) {
  if (!MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  DisturbanceErrorLearner learner(MakeNet(9, 0.1), MakeBpp(),
                                  MakeSpec(0.05, Eigen::Vector2d(1.0, 1.0)));
  const Eigen::VectorXd d = Disturbance(0.7);
  const Eigen::Vector2d delta_u_d(0.1, -0.2);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  learner.Step(d, delta_u_d, true, u);
  double total = 0.0;
  {
    MallocCounter counter;
    for (int k = 0; k < 10; ++k) total += learner.Step(d, delta_u_d, k % 3 != 0, u);
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_GT(total, 0.0);  // it did learn inside the guard
}

}  // namespace
}  // namespace neurodmc::learner
