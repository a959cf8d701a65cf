// The pieces of the filtered update (learner/LEARNING.md) against independent truths:
// finite differences for the gradients, the inputs as they were for the BPP's memory.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "learner/bpp.h"
#include "learner/disturbance_error_learner.h"
#include "learner/filtered_jacobian.h"
#include "learner/mlp.h"
#include "tests/support/malloc_counter.h"

namespace neurodmc::learner {
namespace {

Eigen::VectorXd Output(const Mlp& network, const Eigen::VectorXd& input) {
  ForwardPass pass = network.MakeForwardPass();
  network.Forward(input, &pass);
  return pass.layer_outputs.back();
}

// A filtered-update spec with two MVs; the caller adds the A_j.
LearnerSpec FilteredSpec(double learning_rate, const Eigen::Vector2d& output_scale) {
  LearnerSpec spec;
  spec.learning_rate = learning_rate;
  spec.output_scale = output_scale;
  spec.update = LearnerUpdate::kFiltered;
  return spec;
}

// ∂O/∂W by central differences, one weight at a time, in OutputJacobian()'s order.
Eigen::MatrixXd NumericJacobian(Mlp network, const Eigen::VectorXd& input) {
  Eigen::MatrixXd jacobian(network.num_outputs(), network.num_weights());
  const double h = 1e-6;
  Eigen::Index column = 0;
  for (std::size_t m = 0; m < network.weights().size(); ++m) {
    for (Eigen::Index i = 0; i < network.weights()[m].size(); ++i, ++column) {
      double& w = network.mutable_weights()[m].data()[i];
      const double saved = w;
      w = saved + h;
      const Eigen::VectorXd up = Output(network, input);
      w = saved - h;
      const Eigen::VectorXd down = Output(network, input);
      w = saved;
      jacobian.col(column) = (up - down) / (2 * h);
    }
  }
  return jacobian;
}

TEST(FilteredUpdateTest, OutputJacobianIsTheFiniteDifferenceOne) {
  for (bool bias : {false, true}) {
    Mlp network({5, 7, 4, 3}, bias);
    network.InitializeRandom(3, 0.8);
    const Eigen::VectorXd input = Eigen::VectorXd::LinSpaced(5, -0.9, 0.7);
    ForwardPass pass = network.MakeForwardPass();
    network.Forward(input, &pass);
    BackpropWorkspace workspace = network.MakeWorkspace();
    Eigen::MatrixXd jacobian(3, network.num_weights());
    network.OutputJacobian(pass, &workspace, jacobian);
    EXPECT_LT((jacobian - NumericJacobian(network, input)).cwiseAbs().maxCoeff(), 1e-8);
    // AddToWeights walks the same order: a step along row 0 moves output 0 to first order.
    Mlp moved = network;
    moved.AddToWeights(jacobian.row(0).transpose(), 1e-7);
    const double change = Output(moved, input)[0] - pass.layer_outputs.back()[0];
    EXPECT_NEAR(change, 1e-7 * jacobian.row(0).squaredNorm(), 1e-12);
  }
}

// One back-propagation of v gives vᵀ ∂O/∂W (the filtered update fills Φ's rows so), and it
// adds to the row, whether the row is contiguous or a row of a column-major matrix.
TEST(FilteredUpdateTest, AnOutputGradientIsVTimesTheFiniteDifferenceJacobian) {
  for (bool bias : {false, true}) {
    Mlp network({5, 7, 4, 3}, bias);
    network.InitializeRandom(5, 0.8);
    const Eigen::VectorXd input = Eigen::VectorXd::LinSpaced(5, 0.6, -0.4);
    ForwardPass pass = network.MakeForwardPass();
    network.Forward(input, &pass);
    BackpropWorkspace workspace = network.MakeWorkspace();
    const Eigen::Vector3d v(0.7, -1.3, 2.1);
    const Eigen::RowVectorXd expected = v.transpose() * NumericJacobian(network, input);
    Eigen::MatrixXd column_major = Eigen::MatrixXd::Zero(2, network.num_weights());
    column_major.row(1).setConstant(0.25);
    network.AddOutputGradient(pass, v, &workspace, column_major.row(1));
    EXPECT_LT((column_major.row(1).array() - 0.25 - expected.array()).abs().maxCoeff(), 1e-8);
    EXPECT_EQ(column_major.row(0).cwiseAbs().maxCoeff(), 0.0);
    Eigen::RowVectorXd contiguous = Eigen::RowVectorXd::Zero(network.num_weights());
    network.AddOutputGradient(pass, v, &workspace, contiguous);
    EXPECT_LT((contiguous - expected).cwiseAbs().maxCoeff(), 1e-8);
  }
}

// The batched Φ = Σ_j A_j ∂O(k−j)/∂W against two truths: one back-propagation per row of
// each A_j at each input (AddOutputGradient), and the finite-difference Jacobians.
TEST(FilteredUpdateTest, TheBatchedJacobianIsTheSumOfOnePassPerSample) {
  for (bool bias : {false, true}) {
    Mlp network({4, 6, 5, 2}, bias);
    network.InitializeRandom(11, 0.9);
    const int passes = 5, rows = 3;
    std::vector<Eigen::MatrixXd> effect;
    for (int j = 0; j < passes; ++j) {
      effect.push_back(Eigen::MatrixXd::NullaryExpr(rows, 2, [j](Eigen::Index r, Eigen::Index c) {
        return std::sin(1.0 + 3.0 * j + 2.0 * static_cast<double>(r) - static_cast<double>(c));
      }));
    }
    FilteredJacobian batched(network, passes, rows);
    const Eigen::MatrixXd inputs = Eigen::MatrixXd::NullaryExpr(
        4, passes, [](Eigen::Index i, Eigen::Index j) { return std::cos(0.7 * i + 1.3 * j); });
    batched.past_inputs() = inputs;
    FilteredJacobian::RowMajorMatrix phi(rows, network.num_weights());
    batched.Compute(network, effect, &phi);

    Eigen::MatrixXd per_pass = Eigen::MatrixXd::Zero(rows, network.num_weights());
    Eigen::MatrixXd numeric = per_pass;
    ForwardPass pass = network.MakeForwardPass();
    BackpropWorkspace workspace = network.MakeWorkspace();
    for (int j = 0; j < passes; ++j) {
      network.Forward(inputs.col(j), &pass);
      for (int r = 0; r < rows; ++r) {
        const Eigen::VectorXd v = effect[static_cast<std::size_t>(j)].row(r).transpose();
        network.AddOutputGradient(pass, v, &workspace, per_pass.row(r));
      }
      numeric += effect[static_cast<std::size_t>(j)] * NumericJacobian(network, inputs.col(j));
    }
    EXPECT_LT((phi - per_pass).cwiseAbs().maxCoeff(), 1e-13 * per_pass.cwiseAbs().maxCoeff());
    EXPECT_LT((phi - numeric).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_GT(per_pass.cwiseAbs().minCoeff(), 0.0);  // every weight reached: nothing left out
  }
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

// One filtered step is the regularised Gauss-Newton step ΔW = −η Φᵀ(ΦΦᵀ + λI)⁻¹ e, with
// e = c + Σ_j A_j O(k−j), O(k−j) the network's output on the input of sample k−j and
// Φ = ∂e/∂W by finite differences; λ = regularization · (Σ_j ‖A_j‖)².
TEST(FilteredUpdateTest, OneStepIsTheGaussNewtonStepOnTheFilteredError) {
  const int m = 3;
  Mlp network({2, 5, 2});
  network.InitializeRandom(9, 0.6);
  LearnerSpec spec = FilteredSpec(0.05, Eigen::Vector2d(2.0, 0.5));
  double effect_sum = 0.0;
  for (int j = 0; j < m; ++j) {
    Eigen::MatrixXd a(3, 2);
    a << 1.0 / (j + 1), 0.2, -0.4, 0.9 - 0.3 * j, 0.1 * j, -0.5;
    spec.network_effect.push_back(a);
    effect_sum += a.norm();
  }
  DisturbanceErrorLearner learner(network, Bpp({{0, 1}, Eigen::VectorXd::Constant(1, 1.5), m - 1}),
                                  spec);
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  const Eigen::Vector2d no_move = Eigen::Vector2d::Zero();
  for (int k = 0; k < 6; ++k) {
    learner.Step(Eigen::VectorXd::Constant(1, std::cos(1.3 * k)), no_move, false, u,
                 Eigen::Vector3d::Zero());
  }
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(3, learner.network().num_weights());
  Eigen::Vector3d e(0.4, -0.7, 0.2);
  std::vector<Eigen::VectorXd> inputs;  // the input of sample k − 1 − j
  for (int j = 0; j < m; ++j) {
    inputs.emplace_back(learner.bpp().input_size());
    learner.bpp().PastInput(j, inputs.back());
    phi += spec.network_effect[j] * NumericJacobian(learner.network(), inputs.back());
    e += spec.network_effect[j] * Output(learner.network(), inputs.back());
  }
  const double lambda = spec.regularization * effect_sum * effect_sum;
  const Eigen::MatrixXd gram = phi * phi.transpose() + lambda * Eigen::MatrixXd::Identity(3, 3);
  const Eigen::VectorXd expected = -spec.learning_rate * phi.transpose() * gram.ldlt().solve(e);
  std::vector<Eigen::MatrixXd> before = learner.network().weights();
  learner.Step(Eigen::VectorXd::Constant(1, 0.3), no_move, true, u, e);
  Eigen::Index offset = 0;
  for (std::size_t l = 0; l < before.size(); ++l) {
    const Eigen::MatrixXd step = learner.network().weights()[l] - before[l];
    const Eigen::Map<const Eigen::VectorXd> flat(step.data(), step.size());
    EXPECT_LT((flat - expected.segment(offset, step.size())).cwiseAbs().maxCoeff(),
              1e-7 * expected.cwiseAbs().maxCoeff())
        << "matrix " << l;
    offset += step.size();
  }
  // To first order the step removes η of e: the error after it, on the same inputs.
  Eigen::Vector3d after(0.4, -0.7, 0.2);
  for (int j = 0; j < m; ++j)
    after += spec.network_effect[j] * Output(learner.network(), inputs[j]);
  EXPECT_LT(after.norm(), e.norm());
  EXPECT_GT(after.norm(), (1.0 - 2 * spec.learning_rate) * e.norm());
}

// At twice the shipped Wood-Berry window (a 4-10-2 network, 60 past samples, 4 error rows)
// the batched products are past Eigen's coefficient-wise sizes: they still take no heap memory.
TEST(FilteredUpdateTest, AFilteredStepDoesNotAllocate) {
  if (!testing::MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  const int m = 60;
  Mlp network({4, 10, 2});
  network.InitializeRandom(5, 0.3);
  LearnerSpec spec = FilteredSpec(0.05, Eigen::Vector2d(1.0, 1.0));
  for (int j = 0; j < m; ++j) {
    spec.network_effect.push_back(Eigen::MatrixXd::Constant(4, 2, 1.0 / (1.0 + j)));
  }
  DisturbanceErrorLearner learner(
      network, Bpp({{0, 1, 2, 3}, Eigen::VectorXd::Constant(1, 2.0), m - 1}), spec);
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  const Eigen::Vector2d move(0.1, -0.2);
  const Eigen::Vector4d error(0.3, -0.1, 0.2, 0.05);
  const std::vector<Eigen::MatrixXd> before = learner.network().weights();
  for (int k = 0; k < 3; ++k) learner.Step(Eigen::VectorXd::Constant(1, 0.5), move, true, u, error);
  Eigen::VectorXd d(1);  // made here: a VectorXd expression passed to Step would be a temporary
  {
    testing::MallocCounter counter;
    for (int k = 0; k < 10; ++k) {
      d[0] = std::sin(k);
      learner.Step(d, move, true, u, error);
      learner.PrepareNextStep();
    }
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_GT((learner.network().weights()[0] - before[0]).norm(), 0.0);  // it did learn
}

// PrepareNextStep() moves work earlier and changes nothing: three learners on the same
// samples, one never prepared, one prepared after every step, one prepared and then given
// new weights through mutable_network() (which must discard what was prepared), end with
// bit-identical weights and outputs.
TEST(FilteredUpdateTest, PreparingTheNextStepChangesNoResult) {
  const int m = 3;
  Mlp network({2, 6, 2});
  network.InitializeRandom(4, 0.6);
  LearnerSpec spec = FilteredSpec(0.2, Eigen::Vector2d(1.0, 0.5));
  for (int j = 0; j < m; ++j) {
    Eigen::MatrixXd a(2, 2);
    a << 0.8 / (j + 1), 0.1, -0.3, 0.6 - 0.2 * j;
    spec.network_effect.push_back(a);
  }
  const Bpp bpp({{0, 1}, Eigen::VectorXd::Constant(1, 1.0), m - 1});
  DisturbanceErrorLearner plain(network, bpp, spec);
  DisturbanceErrorLearner prepared(network, bpp, spec);
  DisturbanceErrorLearner replaced(network, bpp, spec);
  Mlp other = network;
  other.InitializeRandom(11, 0.6);
  Eigen::Vector2d u_plain, u_prepared, u_replaced;
  for (int k = 0; k < 30; ++k) {
    const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, std::sin(0.9 * k));
    const Eigen::Vector2d move(0.05 * std::cos(k), -0.02 * k);
    const Eigen::Vector2d e(std::sin(0.4 * k), 0.3 - 0.05 * k);
    if (k == 12) {  // both change weights; one had prepared with the old ones
      plain.mutable_network() = other;
      prepared.mutable_network() = other;
      replaced.mutable_network() = other;
    }
    plain.Step(d, move, true, u_plain, e);
    prepared.Step(d, move, true, u_prepared, e);
    replaced.Step(d, move, true, u_replaced, e);
    prepared.PrepareNextStep();
    prepared.PrepareNextStep();  // twice is once
    replaced.PrepareNextStep();
    ASSERT_EQ(u_prepared, u_plain) << k;
    ASSERT_EQ(u_replaced, u_plain) << k;
  }
  EXPECT_EQ(prepared.network().weights(), plain.network().weights());
  EXPECT_EQ(replaced.network().weights(), plain.network().weights());
  EXPECT_NE(plain.network().weights(), network.weights());  // it did learn
}

// The step does not depend on the units: A_j and e × 1000 give the same weights.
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
  LearnerSpec spec = FilteredSpec(0.1, Eigen::Vector2d(1.0, 1.0));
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
