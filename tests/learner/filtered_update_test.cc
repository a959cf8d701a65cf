// The pieces of the filtered update (learner/LEARNING.md) against independent truths:
// finite differences for the gradients, the inputs as they were for the BPP's memory.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <vector>

#include "learner/bpp.h"
#include "learner/disturbance_error_learner.h"
#include "learner/mlp.h"

namespace neurodmc::learner {
namespace {

Eigen::VectorXd Output(const Mlp& network, const Eigen::VectorXd& input) {
  ForwardPass pass = network.MakeForwardPass();
  network.Forward(input, &pass);
  return pass.layer_outputs.back();
}

// ∂(cᵀ O)/∂W by central differences, one weight at a time.
std::vector<Eigen::MatrixXd> NumericGradient(Mlp network, const Eigen::VectorXd& input,
                                             const Eigen::VectorXd& c) {
  std::vector<Eigen::MatrixXd> gradient = network.MakeGradient();
  const double h = 1e-6;
  for (std::size_t m = 0; m < gradient.size(); ++m) {
    for (Eigen::Index i = 0; i < gradient[m].size(); ++i) {
      double& w = network.mutable_weights()[m].data()[i];
      const double saved = w;
      w = saved + h;
      const double up = c.dot(Output(network, input));
      w = saved - h;
      const double down = c.dot(Output(network, input));
      w = saved;
      gradient[m].data()[i] = (up - down) / (2 * h);
    }
  }
  return gradient;
}

TEST(FilteredUpdateTest, AccumulatedGradientIsTheFiniteDifferenceOne) {
  for (bool bias : {false, true}) {
    Mlp network({5, 7, 4, 3}, bias);
    network.InitializeRandom(3, 0.8);
    const Eigen::VectorXd input = Eigen::VectorXd::LinSpaced(5, -0.9, 0.7);
    const Eigen::Vector3d c(0.3, -1.1, 0.6);
    ForwardPass pass = network.MakeForwardPass();
    network.Forward(input, &pass);
    BackpropWorkspace workspace = network.MakeWorkspace();
    std::vector<Eigen::MatrixXd> gradient = network.MakeGradient();
    network.AccumulateGradient(pass, c, &workspace, &gradient);
    const std::vector<Eigen::MatrixXd> numeric = NumericGradient(network, input, c);
    for (std::size_t m = 0; m < gradient.size(); ++m) {
      EXPECT_LT((gradient[m] - numeric[m]).cwiseAbs().maxCoeff(), 1e-8) << "matrix " << m;
    }
    // Accumulating adds: a second call doubles it.
    network.AccumulateGradient(pass, c, &workspace, &gradient);
    EXPECT_LT((gradient[0] - 2 * numeric[0]).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(FilteredUpdateTest, GradientEnergyIsTheJacobiansSquaredNorm) {
  Mlp network({4, 6, 2}, true);
  network.InitializeRandom(5, 0.7);
  const Eigen::VectorXd input = Eigen::Vector4d(0.5, -0.2, 0.9, -0.6);
  double expected = 0.0;
  for (int j = 0; j < 2; ++j) {
    for (const Eigen::MatrixXd& g : NumericGradient(network, input, Eigen::Vector2d::Unit(j))) {
      expected += g.squaredNorm();
    }
  }
  ForwardPass pass = network.MakeForwardPass();
  network.Forward(input, &pass);
  BackpropWorkspace workspace = network.MakeWorkspace();
  EXPECT_NEAR(network.GradientEnergy(pass, &workspace), expected, 1e-8 * expected);
}

TEST(FilteredUpdateTest, TheBppRebuildsThePastInputsAndTheirDifferences) {
  BppSpec spec{{0, 1, 3}, Eigen::Vector2d(2.0, 0.5), 4};
  Bpp plain(spec);
  spec.differences = true;
  Bpp differenced(spec);
  std::vector<Eigen::VectorXd> inputs;  // what input() was after each push
  Eigen::VectorXd past(plain.input_size());
  for (int k = 0; k < 12; ++k) {
    const Eigen::Vector2d d(std::sin(0.7 * k), 0.3 * k - 1.0);
    plain.Push(d);
    differenced.Push(d);
    inputs.push_back(plain.input());
    for (int j = 0; j <= 4 && j <= k; ++j) {
      plain.PastInput(j, past);
      EXPECT_EQ(past, inputs[static_cast<std::size_t>(k - j)]) << k << " " << j;
    }
    // Differences: the first delay as it is, then D(k − delay_n) − D(k − delay_{n−1}).
    const Eigen::VectorXd& x = plain.input();
    const Eigen::VectorXd& y = differenced.input();
    for (int i = 0; i < 2; ++i) {
      EXPECT_DOUBLE_EQ(y[3 * i], x[3 * i]);
      EXPECT_DOUBLE_EQ(y[3 * i + 1], x[3 * i] - x[3 * i + 1]);
      EXPECT_DOUBLE_EQ(y[3 * i + 2], x[3 * i + 1] - x[3 * i + 2]);
    }
  }
}

// One filtered step moves the weights against the gradient of ½‖e‖², where
// e = c + Σ_j A_j O(k−j) and O(k−j) is the network's output on the input of sample k−j.
TEST(FilteredUpdateTest, OneStepDescendsTheFilteredCriterion) {
  const int m = 3;
  Mlp network({2, 5, 2});
  network.InitializeRandom(9, 0.6);
  LearnerSpec spec;
  spec.learning_rate = 1e-3;
  spec.output_scale = Eigen::Vector2d(2.0, 0.5);
  spec.update = LearnerUpdate::kFiltered;
  for (int j = 0; j < m; ++j) {
    Eigen::MatrixXd a(3, 2);
    a << 1.0 / (j + 1), 0.2, -0.4, 0.9 - 0.3 * j, 0.1 * j, -0.5;
    spec.network_effect.push_back(a);
  }
  DisturbanceErrorLearner learner(network, Bpp({{0, 1}, Eigen::VectorXd::Constant(1, 1.5), m - 1}),
                                  spec);
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  const Eigen::Vector2d no_move = Eigen::Vector2d::Zero();
  for (int k = 0; k < 6; ++k) {
    learner.Step(Eigen::VectorXd::Constant(1, std::cos(1.3 * k)), no_move, false, u,
                 Eigen::Vector3d::Zero());
  }
  // The inputs of samples k−1 … k−m, as the BPP holds them now.
  std::vector<Eigen::VectorXd> inputs;
  for (int j = 0; j < m; ++j) {
    Eigen::VectorXd x(learner.bpp().input_size());
    learner.bpp().PastInput(j, x);
    inputs.push_back(x);
  }
  const Eigen::Vector3d c(0.4, -0.7, 0.2);
  const auto criterion = [&](const Mlp& net) {
    Eigen::VectorXd e = c;
    for (int j = 0; j < m; ++j) e += spec.network_effect[j] * Output(net, inputs[j]);
    return e;
  };
  const Eigen::VectorXd e = criterion(learner.network());
  // −∇ ½‖e‖² = −Σ_j ∂(A_jᵀ e · O(k−j))/∂W, by finite differences.
  std::vector<Eigen::MatrixXd> descent = learner.network().MakeGradient();
  for (int j = 0; j < m; ++j) {
    const std::vector<Eigen::MatrixXd> g =
        NumericGradient(learner.network(), inputs[j], spec.network_effect[j].transpose() * e);
    for (std::size_t l = 0; l < g.size(); ++l) descent[l] -= g[l];
  }
  const std::vector<Eigen::MatrixXd> before = learner.network().weights();
  learner.Step(Eigen::VectorXd::Constant(1, 0.3), no_move, true, u, e);
  double dot = 0.0, step_norm = 0.0, descent_norm = 0.0;
  for (std::size_t l = 0; l < before.size(); ++l) {
    const Eigen::MatrixXd step = learner.network().weights()[l] - before[l];
    dot += (step.array() * descent[l].array()).sum();
    step_norm += step.squaredNorm();
    descent_norm += descent[l].squaredNorm();
  }
  EXPECT_GT(step_norm, 0.0);
  EXPECT_NEAR(dot / std::sqrt(step_norm * descent_norm), 1.0, 1e-6) << "along −∇";
}

// The normalised step removes at most about the fraction η of e, whatever the scale of the
// effect: A_j × 1000 gives the same step in the weights.
TEST(FilteredUpdateTest, TheNormalisedStepDoesNotDependOnTheEffectsScale) {
  std::vector<std::vector<Eigen::MatrixXd>> weights_after;
  for (double scale : {1.0, 1000.0}) {
    Mlp network({2, 4, 1});
    network.InitializeRandom(2, 0.5);
    LearnerSpec spec;
    spec.learning_rate = 0.2;
    spec.output_scale = Eigen::VectorXd::Constant(1, 1.0);
    spec.update = LearnerUpdate::kFiltered;
    spec.network_effect = {Eigen::MatrixXd::Constant(1, 1, 0.5 * scale),
                           Eigen::MatrixXd::Constant(1, 1, 0.25 * scale)};
    DisturbanceErrorLearner learner(network, Bpp({{0, 1}, Eigen::VectorXd::Constant(1, 1.0), 1}),
                                    spec);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(1);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
    for (int k = 0; k < 20; ++k) {
      const Eigen::VectorXd e = Eigen::VectorXd::Constant(1, scale * (0.1 + 0.05 * k));
      learner.Step(Eigen::VectorXd::Constant(1, std::sin(0.4 * k)), zero, true, u, e);
    }
    weights_after.push_back(learner.network().weights());
  }
  for (std::size_t l = 0; l < weights_after[0].size(); ++l) {
    EXPECT_LT((weights_after[0][l] - weights_after[1][l]).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(FilteredUpdateTest, ItRefusesAnEffectThatDoesNotFit) {
  Mlp network({2, 3, 2});
  LearnerSpec spec;
  spec.learning_rate = 0.1;
  spec.output_scale = Eigen::Vector2d(1.0, 1.0);
  spec.update = LearnerUpdate::kFiltered;
  EXPECT_THROW(DisturbanceErrorLearner(network, Bpp({{0, 1}, Eigen::VectorXd::Ones(1), 0}), spec),
               std::invalid_argument);  // no effect
  spec.network_effect = {Eigen::MatrixXd::Ones(2, 2), Eigen::MatrixXd::Ones(2, 2)};
  EXPECT_THROW(DisturbanceErrorLearner(network, Bpp({{0, 1}, Eigen::VectorXd::Ones(1), 0}), spec),
               std::invalid_argument);  // the BPP does not look back far enough
  spec.network_effect = {Eigen::MatrixXd::Ones(2, 3)};
  EXPECT_THROW(DisturbanceErrorLearner(network, Bpp({{0, 1}, Eigen::VectorXd::Ones(1), 0}), spec),
               std::invalid_argument);  // not one column per MV
}

}  // namespace
}  // namespace neurodmc::learner
