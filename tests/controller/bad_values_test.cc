// Bad CV readings the industrial way, in a closed loop on the Wood-Berry column: a CV
// without a good reading is predicted for its budget (PRED), then dropped from the DMC
// (DROP) or, when critical, sheds the controller to hold (SHED); it returns through a
// set-point ramp, and learning pauses meanwhile.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "controller/controller_node.h"
#include "plant/transfer_function_plant.h"
#include "tests/controller/wood_berry_fixture.h"
#include "tests/support/malloc_counter.h"

namespace neurodmc::controller {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// x_B (CV 2) handled: 3 predicted samples, then dropped; back through a 5-sample ramp.
BadValuePolicy XbPolicy(bool xb_critical = false, int xd_budget = -1) {
  BadValuePolicy policy;
  policy.budget = Eigen::Vector2i(xd_budget, 3);
  policy.critical = {false, xb_critical};
  policy.return_samples = 5;
  return policy;
}

ValidRanges Ranges() {
  ValidRanges ranges;
  ranges.output_min = Eigen::Vector2d(-10, -10);
  ranges.output_max = Eigen::Vector2d(10, 10);
  return ranges;
}

struct Sample {
  std::vector<CvState> states;
  Eigen::VectorXd u, y;
  bool learning = false;
  Rejection rejection = Rejection::kNone;
};

// 120 samples: the feed steps +0.3 at k = 10; x_B reads `reading(k)` (NaN, wild) in
// [bad_from, bad_to), its true value otherwise.
std::vector<Sample> RunLoop(ControllerNode& node, int bad_from, int bad_to, double wild,
                            int cv = 1) {
  plant::TransferFunctionPlant plant(testing::WoodBerryPaper(), testing::kWoodBerrySampleTime);
  std::vector<Sample> samples;
  for (int k = 0; k < 120; ++k) {
    const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, k >= 10 ? 0.3 : 0.0);
    Eigen::VectorXd reading = plant.output();
    if (k >= bad_from && k < bad_to) reading[cv] = (k % 2 == 0) ? kNan : wild;
    (void)node.OnDisturbance(static_cast<std::uint64_t>(k), d);
    const auto out = node.OnMeasurement(static_cast<std::uint64_t>(k), 3.0 * k, reading);
    EXPECT_TRUE(out && out->publish_control) << k;
    Sample sample;
    sample.states = node.cv_health().states();
    sample.u = *out->u;
    sample.y = plant.output();
    sample.learning = out->stepped && out->step->learning;
    sample.rejection = out->rejection;
    samples.push_back(sample);
    EXPECT_EQ(plant.Advance(*out->u, d), plant::AdvanceStatus::kOk);
  }
  return samples;
}

double LargestMove(const std::vector<Sample>& samples, int from, int to) {
  double largest = 0.0;
  for (int k = from; k < to; ++k) {
    largest = std::max(largest, (samples[k].u - samples[k - 1].u).lpNorm<Eigen::Infinity>());
  }
  return largest;
}

TEST(BadValuesTest, PredThenDropThenBackInControlWithLearningPaused) {
  ControllerNode node(testing::WoodBerryNeuralDmc(true), true, {}, Ranges(), XbPolicy());
  ControllerNode clean(testing::WoodBerryNeuralDmc(true), true, {}, Ranges(), XbPolicy());
  const std::vector<Sample> bad = RunLoop(node, 40, 60, 1e6);
  const std::vector<Sample> reference = RunLoop(clean, 0, 0, 0.0);
  for (int k = 0; k < 120; ++k) {
    const CvState expected = k < 40 || k >= 60 ? CvState::kGood
                             : k < 43          ? CvState::kPredicted
                                               : CvState::kDropped;
    EXPECT_EQ(bad[k].states[1], expected) << k;
    EXPECT_EQ(bad[k].states[0], CvState::kGood) << k;
    EXPECT_EQ(bad[k].rejection, Rejection::kNone) << k;  // every sample used
    EXPECT_TRUE(bad[k].u.allFinite()) << k;
    // Learning pauses from the first bad read until the last sample of the ramp back (which
    // works towards the set point itself).
    if (k >= 40 && k < 64) {
      EXPECT_FALSE(bad[k].learning) << k;
    }
    if (k < 40) {
      EXPECT_EQ(bad[k].u, reference[k].u) << "before the outage the runs are one";
    }
  }
  EXPECT_TRUE(bad[30].learning);
  EXPECT_TRUE(bad[100].learning);
  EXPECT_EQ(node.counters().rejected, 0u);
  EXPECT_EQ(node.cv_health().bad_reads(), 20u);
  EXPECT_EQ(node.cv_health().drops(), 1u);
  // Bumpless: the moves of the return are no larger than those the disturbance itself asked
  // for, and the loop settles back: x_B near its set point at the end.
  EXPECT_LE(LargestMove(bad, 60, 70), LargestMove(reference, 10, 40));
  EXPECT_LT(std::abs(bad.back().y[1]), 0.05);
  EXPECT_LT(std::abs(bad.back().y[0]), 0.05);
}

TEST(BadValuesTest, ACriticalCvShedsToHoldAndReturns) {
  ControllerNode node(testing::WoodBerryNeuralDmc(true), true, {}, Ranges(),
                      XbPolicy(/*xb_critical=*/true));
  const std::vector<Sample> run = RunLoop(node, 40, 50, 1e6);
  for (int k = 44; k < 50; ++k) {
    EXPECT_EQ(run[k].states[1], CvState::kShed) << k;
    EXPECT_EQ(run[k].u, run[43].u) << "SHED holds the MVs exactly, " << k;
  }
  EXPECT_EQ(run[50].states[1], CvState::kGood);
  EXPECT_EQ(node.cv_health().sheds(), 1u);
  EXPECT_LT(std::abs(run.back().y[1]), 0.05);
  EXPECT_LT(std::abs(run.back().y[0]), 0.05);
}

TEST(BadValuesTest, ACvThePolicyLeavesOutStillRejectsTheSample) {
  ControllerNode node(testing::WoodBerryNeuralDmc(true), true, {}, Ranges(), XbPolicy());
  const std::vector<Sample> run = RunLoop(node, 40, 42, 1e6, /*cv=*/0);  // x_D: budget none
  EXPECT_EQ(run[40].rejection, Rejection::kNonFinite);
  EXPECT_EQ(run[41].rejection, Rejection::kOutOfRange);
  EXPECT_EQ(run[41].u, run[39].u);
  EXPECT_EQ(node.counters().rejected, 2u);
  EXPECT_EQ(node.cv_health().bad_reads(), 0u);
}

// A measurement rejected while an earlier one waits for its disturbance must leave the
// waiting one's bad CVs as they were (they were judged apart, then kept with it).
TEST(BadValuesTest, ARejectedMeasurementLeavesTheWaitingOnesBadCvs) {
  ControllerNode node(testing::WoodBerryNeuralDmc(true), true, {}, Ranges(), XbPolicy());
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(1);
  node.OnDisturbance(0, d);
  ASSERT_TRUE(node.OnMeasurement(0, 0.0, Eigen::Vector2d(0.1, 0.2))->stepped);
  EXPECT_FALSE(node.OnMeasurement(1, 3.0, Eigen::Vector2d(0.1, kNan)).has_value());  // waits
  const auto rejected = node.OnMeasurement(2, 6.0, Eigen::Vector2d(kNan, 0.2));      // x_D: none
  ASSERT_TRUE(rejected.has_value());
  EXPECT_EQ(rejected->rejection, Rejection::kNonFinite);
  const auto stepped = node.OnDisturbance(1, d);
  ASSERT_TRUE(stepped && stepped->stepped);
  EXPECT_EQ(node.cv_health().state(1), CvState::kPredicted);
  EXPECT_EQ(node.cv_health().state(0), CvState::kGood);
}

TEST(BadValuesTest, BadReadsDoNotAllocate) {
  if (!testing::MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  ControllerNode node(testing::WoodBerryNeuralDmc(true), true, {}, Ranges(), XbPolicy(true, 2));
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(1);
  node.OnDisturbance(0, d);
  (void)node.OnMeasurement(0, 0.0, Eigen::Vector2d(0.1, 0.2));
  testing::MallocCounter counter;
  for (std::uint64_t k = 1; k < 40; ++k) {
    // x_B bad for 6 samples of every 12 (PRED, then SHED), x_D for 5 of every 9.
    const double xb = k % 12 < 6 ? kNan : 0.2;
    const double xd = k % 9 < 5 ? 1e6 : 0.1;
    node.OnDisturbance(k, d);
    (void)node.OnMeasurement(k, 3.0 * static_cast<double>(k), Eigen::Vector2d(xd, xb));
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace neurodmc::controller
