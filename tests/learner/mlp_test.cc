#include "learner/mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/random.h"
#include "tests/support/malloc_counter.h"

namespace neurodmc::learner {
namespace {

using neurodmc::testing::MallocCounter;

Eigen::VectorXd RandomVector(Rng& rng, int size, double lo, double hi) {
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = UniformReal(rng, lo, hi);
  return v;
}

// E = ½‖T − O^L‖² for the network's current weights.
double HalfSquaredError(const Mlp& net, const Eigen::VectorXd& input,
                        const Eigen::VectorXd& target) {
  ForwardPass pass = net.MakeForwardPass();
  net.Forward(input, &pass);
  return 0.5 * (target - pass.layer_outputs.back()).squaredNorm();
}

TEST(MlpTest, RejectsTooFewLayers) {
  try {
    Mlp net({4});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at least 2 entries, got 1"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(Mlp(std::vector<int>{}), std::invalid_argument);
}

TEST(MlpTest, RejectsLayerSizeBelowOne) {
  try {
    Mlp net({4, 0, 2});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("layer_sizes[1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("got 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Mlp({-3, 2}), std::invalid_argument);
}

TEST(MlpTest, WeightShapesWithAndWithoutBias) {
  const Mlp plain({4, 10, 2});
  ASSERT_EQ(plain.weights().size(), 2u);
  EXPECT_EQ(plain.weights()[0].rows(), 10);
  EXPECT_EQ(plain.weights()[0].cols(), 4);
  EXPECT_EQ(plain.weights()[1].rows(), 2);
  EXPECT_EQ(plain.weights()[1].cols(), 10);
  EXPECT_EQ(plain.num_weights(), 4 * 10 + 10 * 2);
  EXPECT_FALSE(plain.has_bias());
  EXPECT_EQ(plain.num_inputs(), 4);
  EXPECT_EQ(plain.num_outputs(), 2);

  const Mlp biased({3, 5, 4, 2}, true);
  ASSERT_EQ(biased.weights().size(), 3u);
  EXPECT_EQ(biased.weights()[0].cols(), 4);
  EXPECT_EQ(biased.weights()[1].cols(), 6);
  EXPECT_EQ(biased.weights()[2].cols(), 5);
  EXPECT_EQ(biased.num_weights(), 5 * 4 + 4 * 6 + 2 * 5);
  EXPECT_TRUE(biased.has_bias());
}

TEST(MlpTest, InitializeRandomIsSeededAndBounded) {
  Mlp a({4, 10, 2}, true), b({4, 10, 2}, true), c({4, 10, 2}, true);
  a.InitializeRandom(42, 0.1);
  b.InitializeRandom(42, 0.1);
  c.InitializeRandom(43, 0.1);
  bool any_differs = false;
  for (std::size_t l = 0; l < a.weights().size(); ++l) {
    EXPECT_TRUE(a.weights()[l] == b.weights()[l]);
    EXPECT_LE(a.weights()[l].cwiseAbs().maxCoeff(), 0.1);
    // Uniform on [-0.1, 0.1]: the largest of dozens of draws is far from zero.
    EXPECT_GT(a.weights()[l].cwiseAbs().maxCoeff(), 0.05);
    any_differs = any_differs || a.weights()[l] != c.weights()[l];
  }
  EXPECT_TRUE(any_differs);
  EXPECT_THROW(a.InitializeRandom(1, -1.0), std::invalid_argument);
  EXPECT_THROW(a.InitializeRandom(1, std::nan("")), std::invalid_argument);
}

TEST(MlpTest, ForwardMatchesHandComputedNet) {
  Mlp net({2, 2, 1});
  net.mutable_weights()[0] << 0.5, -0.25, 0.1, 0.2;
  net.mutable_weights()[1] << 0.3, -0.7;
  ForwardPass pass = net.MakeForwardPass();
  net.Forward(Eigen::Vector2d(1.0, 2.0), &pass);
  ASSERT_EQ(pass.layer_outputs.size(), 3u);
  EXPECT_EQ(pass.layer_outputs[0], Eigen::Vector2d(1.0, 2.0));
  // h1 = tanh(0.5·1 − 0.25·2) = 0, h2 = tanh(0.1·1 + 0.2·2) = tanh(0.5).
  EXPECT_NEAR(pass.layer_outputs[1][0], 0.0, 1e-16);
  EXPECT_NEAR(pass.layer_outputs[1][1], 0.46211715726000974, 1e-15);
  // o = tanh(0.3·0 − 0.7·tanh(0.5)).
  EXPECT_NEAR(pass.layer_outputs[2][0], -0.31265197160951097, 1e-15);
}

TEST(MlpTest, ForwardWithBiasMatchesHandComputedNet) {
  Mlp net({2, 2, 1}, true);
  net.mutable_weights()[0] << 0.5, -0.25, 0.1, 0.1, 0.2, -0.3;  // last column: bias
  net.mutable_weights()[1] << 0.3, -0.7, 0.05;
  ForwardPass pass = net.MakeForwardPass();
  net.Forward(Eigen::Vector2d(1.0, 2.0), &pass);
  // h1 = tanh(0.5 − 0.5 + 0.1), h2 = tanh(0.1 + 0.4 − 0.3), o = tanh(0.3 h1 − 0.7 h2 + 0.05).
  EXPECT_NEAR(pass.layer_outputs[1][0], 0.09966799462495582, 1e-15);
  EXPECT_NEAR(pass.layer_outputs[1][1], 0.197375320224904, 1e-15);
  EXPECT_NEAR(pass.layer_outputs[2][0], -0.0581964913639214, 1e-15);
}

TEST(MlpDeathTest, ForwardWithWrongInputSizeAborts) {
  const Mlp net({3, 2});
  ForwardPass pass = net.MakeForwardPass();
  const Eigen::VectorXd wrong = Eigen::VectorXd::Zero(4);
  EXPECT_DEATH(net.Forward(wrong, &pass), "num_inputs");
}

struct BackpropCase {
  std::vector<int> layer_sizes;
  bool bias;
};

class MlpBackpropTest : public ::testing::TestWithParam<BackpropCase> {};

// ΔW of Eqs. 3-4 is −∂E/∂W for E = ½‖T − O‖², checked against central differences.
TEST_P(MlpBackpropTest, DeltaWEqualsNegativeGradientByFiniteDifferences) {
  const BackpropCase& param = GetParam();
  Mlp net(param.layer_sizes, param.bias);
  net.InitializeRandom(7, 0.8);  // large enough that every layer matters
  Rng rng(11);
  const Eigen::VectorXd input = RandomVector(rng, net.num_inputs(), -1.0, 1.0);
  const Eigen::VectorXd target = RandomVector(rng, net.num_outputs(), -0.9, 0.9);

  // The numerical gradient at the unchanged weights.
  const double h = 1e-5;
  std::vector<Eigen::MatrixXd> gradient;
  Mlp probe = net;
  for (std::size_t l = 0; l < net.weights().size(); ++l) {
    Eigen::MatrixXd g(net.weights()[l].rows(), net.weights()[l].cols());
    for (Eigen::Index i = 0; i < g.size(); ++i) {
      double& w = probe.mutable_weights()[l].data()[i];
      const double original = w;
      w = original + h;
      const double e_plus = HalfSquaredError(probe, input, target);
      w = original - h;
      const double e_minus = HalfSquaredError(probe, input, target);
      w = original;
      g.data()[i] = (e_plus - e_minus) / (2.0 * h);
    }
    gradient.push_back(g);
  }

  // One step with η = 1 leaves W + ΔW.
  const std::vector<Eigen::MatrixXd> before = net.weights();
  ForwardPass pass = net.MakeForwardPass();
  BackpropWorkspace workspace = net.MakeWorkspace();
  net.Forward(input, &pass);
  net.Backpropagate(pass, target - pass.layer_outputs.back(), 1.0, &workspace);

  for (std::size_t l = 0; l < before.size(); ++l) {
    const Eigen::MatrixXd delta_w = net.weights()[l] - before[l];
    const Eigen::MatrixXd expected = -gradient[l];
    ASSERT_GT(expected.norm(), 1e-3) << "layer " << l << " has no gradient to check";
    const double relative = (delta_w - expected).norm() / expected.norm();
    EXPECT_LT(relative, 1e-6) << "layer " << l << "\nΔW =\n"
                              << delta_w << "\n−∂E/∂W =\n"
                              << expected;
    // Entry by entry, relative to the layer's largest gradient.
    EXPECT_LT((delta_w - expected).cwiseAbs().maxCoeff(), 1e-6 * expected.cwiseAbs().maxCoeff())
        << "layer " << l;
  }
}

INSTANTIATE_TEST_SUITE_P(Nets, MlpBackpropTest,
                         ::testing::Values(BackpropCase{{4, 10, 2}, false},
                                           BackpropCase{{4, 10, 2}, true},
                                           BackpropCase{{3, 5, 4, 2}, false},
                                           BackpropCase{{3, 5, 4, 2}, true}),
                         [](const ::testing::TestParamInfo<BackpropCase>& test) {
                           std::string name;
                           for (int size : test.param.layer_sizes) {
                             name += (name.empty() ? "" : "_") + std::to_string(size);
                           }
                           return name + (test.param.bias ? "_bias" : "_nobias");
                         });

TEST(MlpTest, LearningRateScalesTheStep) {
  Mlp net({3, 5, 4, 2}, true);
  net.InitializeRandom(3, 0.5);
  const Mlp original = net;
  Mlp unit = net;
  const Eigen::Vector3d input(0.3, -0.6, 0.9);
  const Eigen::Vector2d error(0.2, -0.4);
  ForwardPass pass = net.MakeForwardPass();
  BackpropWorkspace workspace = net.MakeWorkspace();
  net.Forward(input, &pass);
  unit.Backpropagate(pass, error, 1.0, &workspace);
  net.Backpropagate(pass, error, 0.25, &workspace);
  for (std::size_t l = 0; l < net.weights().size(); ++l) {
    const Eigen::MatrixXd step = net.weights()[l] - original.weights()[l];
    const Eigen::MatrixXd unit_step = unit.weights()[l] - original.weights()[l];
    EXPECT_GT(unit_step.norm(), 1e-3);
    EXPECT_LT((step - 0.25 * unit_step).norm(), 1e-14);
  }
  // η = 0 leaves every weight exactly as it was.
  Mlp frozen = original;
  frozen.Backpropagate(pass, error, 0.0, &workspace);
  for (std::size_t l = 0; l < frozen.weights().size(); ++l) {
    EXPECT_TRUE(frozen.weights()[l] == original.weights()[l]);
  }
}

TEST(MlpTest, ForwardAndBackpropagateDoNotAllocate) {
  if (!MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  for (const BackpropCase& c : {BackpropCase{{4, 10, 2}, false}, BackpropCase{{3, 5, 4, 2}, true},
                                BackpropCase{{20, 64, 64, 8}, true}}) {
    Mlp net(c.layer_sizes, c.bias);
    net.InitializeRandom(5, 0.3);
    ForwardPass pass = net.MakeForwardPass();
    BackpropWorkspace workspace = net.MakeWorkspace();
    Rng rng(1);
    const Eigen::VectorXd input = RandomVector(rng, net.num_inputs(), -1.0, 1.0);
    const Eigen::VectorXd error = RandomVector(rng, net.num_outputs(), -0.1, 0.1);
    {
      MallocCounter counter;
      net.Forward(input, &pass);
      EXPECT_EQ(counter.count(), 0u) << "Forward";
    }
    {
      MallocCounter counter;
      net.Backpropagate(pass, error, 0.05, &workspace);
      EXPECT_EQ(counter.count(), 0u) << "Backpropagate";
    }
  }
}

}  // namespace
}  // namespace neurodmc::learner
