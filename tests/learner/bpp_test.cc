#include "learner/bpp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/random.h"
#include "tests/support/malloc_counter.h"

namespace neurodmc::learner {
namespace {

using neurodmc::testing::MallocCounter;

BppSpec MakeSpec(std::vector<int> delays, std::vector<double> scales) {
  BppSpec spec;
  spec.delays = std::move(delays);
  spec.disturbance_scale =
      Eigen::Map<const Eigen::VectorXd>(scales.data(), static_cast<Eigen::Index>(scales.size()));
  return spec;
}

void ExpectInvalid(const BppSpec& spec, const std::string& fragment) {
  try {
    Bpp bpp(spec);
    FAIL() << "expected std::invalid_argument containing '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// The input the paper describes, built from the whole history: D_i(k − n) / scale_i, or 0
// before the first sample.
Eigen::VectorXd ReferenceInput(const std::vector<Eigen::VectorXd>& pushed, const BppSpec& spec) {
  const int num_dist = static_cast<int>(spec.disturbance_scale.size());
  const int num_delays = static_cast<int>(spec.delays.size());
  Eigen::VectorXd input = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(num_dist) * num_delays);
  const int k = static_cast<int>(pushed.size()) - 1;
  for (int i = 0; i < num_dist; ++i) {
    for (int n = 0; n < num_delays; ++n) {
      const int sample = k - spec.delays[n];
      if (sample >= 0) input[i * num_delays + n] = pushed[sample][i] / spec.disturbance_scale[i];
    }
  }
  return input;
}

TEST(BppTest, RejectsBadSpecs) {
  ExpectInvalid(MakeSpec({}, {1.0}), "delays must not be empty");
  ExpectInvalid(MakeSpec({-1, 0}, {1.0}), "got -1");
  ExpectInvalid(MakeSpec({0, 2, 2}, {1.0}), "strictly rising");
  ExpectInvalid(MakeSpec({0, 3, 1}, {1.0}), "delays[1] = 3");
  ExpectInvalid(MakeSpec({0, 1}, {}), "disturbance_scale must not be empty");
  ExpectInvalid(MakeSpec({0, 1}, {1.0, 0.0}), "disturbance_scale[1]");
  ExpectInvalid(MakeSpec({0, 1}, {-2.0}), "disturbance_scale[0]");
  ExpectInvalid(MakeSpec({0, 1}, {std::nan("")}), "disturbance_scale[0]");
  ExpectInvalid(MakeSpec({0, 1}, {std::numeric_limits<double>::infinity()}),
                "disturbance_scale[0]");
}

TEST(BppTest, SizesAndZeroBeforeAnyPush) {
  const Bpp bpp(MakeSpec({0, 1, 2, 3}, {2.5}));
  EXPECT_EQ(bpp.num_disturbances(), 1);
  EXPECT_EQ(bpp.input_size(), 4);
  EXPECT_TRUE(bpp.input().isZero(0.0));
}

TEST(BppTest, OrderingDelaysAndScalingByHand) {
  // Two disturbances, delays {0, 1, 3}, scales {2, 0.5}.
  Bpp bpp(MakeSpec({0, 1, 3}, {2.0, 0.5}));
  ASSERT_EQ(bpp.input_size(), 6);
  bpp.Push(Eigen::Vector2d(1.0, 10.0));  // D(1)
  Eigen::VectorXd expected(6);
  // D_0(k), D_0(k−1), D_0(k−3), then D_1(...); older samples are still zero.
  expected << 0.5, 0.0, 0.0, 20.0, 0.0, 0.0;
  EXPECT_EQ(bpp.input(), expected);
  bpp.Push(Eigen::Vector2d(2.0, 20.0));  // D(2)
  expected << 1.0, 0.5, 0.0, 40.0, 20.0, 0.0;
  EXPECT_EQ(bpp.input(), expected);
  bpp.Push(Eigen::Vector2d(3.0, 30.0));  // D(3)
  expected << 1.5, 1.0, 0.0, 60.0, 40.0, 0.0;
  EXPECT_EQ(bpp.input(), expected);
  bpp.Push(Eigen::Vector2d(4.0, 40.0));  // D(4): now D(k−3) = D(1) exists
  expected << 2.0, 1.5, 0.5, 80.0, 60.0, 20.0;
  EXPECT_EQ(bpp.input(), expected);
  bpp.Push(Eigen::Vector2d(5.0, 50.0));  // D(5): the ring has wrapped
  expected << 2.5, 2.0, 1.0, 100.0, 80.0, 40.0;
  EXPECT_EQ(bpp.input(), expected);
}

TEST(BppTest, MatchesFullHistoryReferenceOverManyWraps) {
  const BppSpec spec = MakeSpec({1, 2, 5}, {0.7, 3.0, 1.25});  // no delay 0
  Bpp bpp(spec);
  Rng rng(2024);
  std::vector<Eigen::VectorXd> pushed;
  for (int k = 0; k < 40; ++k) {
    Eigen::Vector3d d(UniformReal(rng, -5, 5), UniformReal(rng, -5, 5), UniformReal(rng, -5, 5));
    pushed.push_back(d);
    bpp.Push(d);
    EXPECT_EQ(bpp.input(), ReferenceInput(pushed, spec)) << "k = " << k;
  }
}

TEST(BppTest, ResetForgetsHistory) {
  Bpp bpp(MakeSpec({0, 1, 2}, {1.0}));
  bpp.Push(Eigen::VectorXd::Constant(1, 3.0));
  bpp.Push(Eigen::VectorXd::Constant(1, 4.0));
  ASSERT_FALSE(bpp.input().isZero(0.0));
  bpp.Reset();
  EXPECT_TRUE(bpp.input().isZero(0.0));
  bpp.Push(Eigen::VectorXd::Constant(1, 5.0));
  EXPECT_EQ(bpp.input(), Eigen::Vector3d(5.0, 0.0, 0.0));
}

TEST(BppTest, PushDoesNotAllocate) {
  if (!MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  Bpp bpp(MakeSpec({0, 1, 2, 3}, {2.0, 1.0}));
  const Eigen::Vector2d d(1.0, -1.0);
  MallocCounter counter;
  for (int k = 0; k < 10; ++k) bpp.Push(d);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace neurodmc::learner
