#include "plant/app/control_hold.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/support/eigen_vectors.h"
#include "tests/support/malloc_counter.h"

namespace neurodmc::plant {
namespace {

using Verdict = ControlHold::Verdict;

using neurodmc::testing::Vec;

TEST(ControlHoldTest, HoldsTheInitialControlUntilTheFirstComes) {
  const ControlHold hold(Vec(1.95, 1.71));
  EXPECT_EQ(hold.u(), Vec(1.95, 1.71));
  EXPECT_FALSE(hold.newest().has_value());
  EXPECT_FALSE(hold.Answers(0));
}

TEST(ControlHoldTest, AControlAnswersItsSampleAndTheOnesBefore) {
  ControlHold hold(Vec(0, 0));
  EXPECT_EQ(hold.Put(5, Vec(1, 2)), Verdict::kHeld);
  EXPECT_EQ(hold.u(), Vec(1, 2));
  EXPECT_EQ(hold.newest(), 5u);
  EXPECT_TRUE(hold.Answers(5));
  EXPECT_TRUE(hold.Answers(0));
  EXPECT_FALSE(hold.Answers(6));
  EXPECT_EQ(hold.Put(6, Vec(3, 4)), Verdict::kHeld);
  EXPECT_EQ(hold.u(), Vec(3, 4));
}

TEST(ControlHoldTest, MalformedControlsAreCountedNeverHeldAndAnswerNothing) {
  ControlHold hold(Vec(7, 8));
  EXPECT_EQ(hold.Put(0, Eigen::VectorXd::Ones(3)), Verdict::kMalformed);  // wrong length
  EXPECT_EQ(hold.Put(0, Vec(1, std::numeric_limits<double>::quiet_NaN())), Verdict::kMalformed);
  EXPECT_EQ(hold.Put(0, Vec(std::numeric_limits<double>::infinity(), 1)), Verdict::kMalformed);
  EXPECT_EQ(hold.malformed(), 3);
  EXPECT_EQ(hold.u(), Vec(7, 8));
  EXPECT_FALSE(hold.Answers(0));
  // A malformed answer to a later sample does not overtake the held one either.
  EXPECT_EQ(hold.Put(1, Vec(1, 1)), Verdict::kHeld);
  EXPECT_EQ(hold.Put(2, Eigen::VectorXd::Zero(1)), Verdict::kMalformed);
  EXPECT_EQ(hold.newest(), 1u);
}

TEST(ControlHoldTest, AnOlderControlIsOvertakenAndDropped) {
  ControlHold hold(Vec(0, 0));
  ASSERT_EQ(hold.Put(5, Vec(5, 5)), Verdict::kHeld);
  EXPECT_EQ(hold.Put(4, Vec(4, 4)), Verdict::kOvertaken);
  EXPECT_EQ(hold.overtaken(), 1);
  EXPECT_EQ(hold.u(), Vec(5, 5));
  EXPECT_EQ(hold.newest(), 5u);
}

// The decided rule (<=): the first answer to a sample is the one the plant applied; a
// repeat (the answer to a re-offered sample) does not replace it.
TEST(ControlHoldTest, ARepeatOfTheSameSampleKeepsTheFirstAnswer) {
  ControlHold hold(Vec(0, 0));
  ASSERT_EQ(hold.Put(3, Vec(1, 1)), Verdict::kHeld);
  EXPECT_EQ(hold.Put(3, Vec(2, 2)), Verdict::kRepeat);
  EXPECT_EQ(hold.repeats(), 1);
  EXPECT_EQ(hold.u(), Vec(1, 1));
}

TEST(ControlHoldTest, PutAllocatesNothing) {
  if (!testing::MallocCounter::supported()) GTEST_SKIP() << "no malloc counter here";
  ControlHold hold(Vec(0, 0));
  const Eigen::VectorXd u = Vec(1, 2), bad = Eigen::VectorXd::Zero(3);
  testing::MallocCounter counter;
  (void)hold.Put(0, u);
  (void)hold.Put(0, u);
  (void)hold.Put(1, bad);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace neurodmc::plant
