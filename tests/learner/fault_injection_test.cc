#include "learner/fault_injection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace neurodmc::learner {
namespace {

// Uniform on [-1, 1] never hits 0 in practice; the tests assert it anyway.
Mlp MakeNet(bool bias = false) {
  Mlp net({4, 10, 2}, bias);
  net.InitializeRandom(17, 1.0);
  return net;
}

// Which weights are zero, flattened layer by layer in storage order.
std::vector<bool> ZeroMask(const Mlp& net) {
  std::vector<bool> mask;
  for (const Eigen::MatrixXd& w : net.weights()) {
    for (Eigen::Index i = 0; i < w.size(); ++i) mask.push_back(w.data()[i] == 0.0);
  }
  return mask;
}

int CountZeros(const Mlp& net) {
  int zeros = 0;
  for (const bool zero : ZeroMask(net)) zeros += zero ? 1 : 0;
  return zeros;
}

TEST(FaultInjectionTest, ZeroesExactlyTheRoundedCount) {
  const Mlp original = MakeNet();
  ASSERT_EQ(original.num_weights(), 60);
  ASSERT_EQ(CountZeros(original), 0);
  // round(fraction · 60); 0.125 · 60 = 7.5 rounds away from zero to 8.
  const std::vector<std::pair<double, int>> cases = {{0.0, 0},   {0.5, 30}, {0.25, 15}, {0.1, 6},
                                                     {0.125, 8}, {0.01, 1}, {0.008, 0}, {1.0, 60}};
  for (const auto& [fraction, expected] : cases) {
    Mlp net = original;
    const int zeroed = ZeroRandomWeights(&net, fraction, 1234);
    EXPECT_EQ(zeroed, expected) << "fraction " << fraction;
    // As many zeros as it claims, so the chosen weights were distinct.
    EXPECT_EQ(CountZeros(net), expected) << "fraction " << fraction;
  }
}

TEST(FaultInjectionTest, LeavesTheOtherWeightsUntouchedAndCountsBias) {
  const Mlp original = MakeNet(true);
  ASSERT_EQ(original.num_weights(), 5 * 10 + 11 * 2);
  Mlp net = original;
  EXPECT_EQ(ZeroRandomWeights(&net, 0.5, 8), 36);
  EXPECT_EQ(CountZeros(net), 36);
  for (std::size_t l = 0; l < net.weights().size(); ++l) {
    const Eigen::MatrixXd& w = net.weights()[l];
    for (Eigen::Index i = 0; i < w.size(); ++i) {
      if (w.data()[i] != 0.0) {
        EXPECT_EQ(w.data()[i], original.weights()[l].data()[i]);
      }
    }
  }
}

TEST(FaultInjectionTest, SeedReproducibleAndSeedsDiffer) {
  Mlp a = MakeNet(), b = MakeNet(), c = MakeNet();
  ZeroRandomWeights(&a, 0.5, 42);
  ZeroRandomWeights(&b, 0.5, 42);
  ZeroRandomWeights(&c, 0.5, 43);
  EXPECT_EQ(ZeroMask(a), ZeroMask(b));
  for (std::size_t l = 0; l < a.weights().size(); ++l) {
    EXPECT_TRUE(a.weights()[l] == b.weights()[l]);
  }
  EXPECT_NE(ZeroMask(a), ZeroMask(c));
}

// Every weight is equally likely to be hit: over many seeds each is zeroed about
// fraction · trials times (a biased shuffle would favour or skip some indices).
TEST(FaultInjectionTest, EveryWeightIsEquallyLikely) {
  const Mlp original = [] {
    Mlp net({3, 3});
    net.InitializeRandom(1, 1.0);
    return net;
  }();
  constexpr int kTrials = 6000;
  std::vector<int> hits(9, 0);
  for (int seed = 0; seed < kTrials; ++seed) {
    Mlp net = original;
    ASSERT_EQ(ZeroRandomWeights(&net, 1.0 / 3.0, static_cast<std::uint64_t>(seed)), 3);
    const std::vector<bool> mask = ZeroMask(net);
    for (std::size_t i = 0; i < mask.size(); ++i) hits[i] += mask[i] ? 1 : 0;
  }
  // Expected 2000 each; the binomial standard deviation is about 37, so ±200 is > 5σ.
  for (std::size_t i = 0; i < hits.size(); ++i) {
    EXPECT_NEAR(hits[i], kTrials / 3.0, 200.0) << "weight " << i;
  }
}

TEST(FaultInjectionTest, FractionOutsideUnitIntervalThrows) {
  Mlp net = MakeNet();
  const Mlp original = net;
  for (const double fraction :
       {-0.01, 1.01, -1.0, 2.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(ZeroRandomWeights(&net, fraction, 1), std::invalid_argument) << fraction;
  }
  EXPECT_EQ(CountZeros(net), 0);
  EXPECT_THROW(ZeroRandomWeights(nullptr, 0.5, 1), std::invalid_argument);
}

}  // namespace
}  // namespace neurodmc::learner
