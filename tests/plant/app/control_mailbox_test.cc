#include "plant/app/control_mailbox.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "tests/support/eigen_vectors.h"

namespace neurodmc::plant {
namespace {

using namespace std::chrono_literals;

using neurodmc::testing::Vec;

TEST(ControlMailboxTest, AWaiterWakesWhenAnotherThreadPutsTheAnswer) {
  ControlMailbox mailbox(Vec(0, 0));
  const RunTime arrival = std::chrono::steady_clock::now();
  std::thread listener([&] {
    (void)mailbox.Put(0, Vec(9, 9));  // answers an earlier sample: no wake-up for sample 1
    (void)mailbox.Put(1, Vec(1, 2), arrival);
  });
  const bool answered = mailbox.WaitUntil(1, std::chrono::steady_clock::now() + 30s);
  listener.join();
  ASSERT_TRUE(answered);
  Eigen::VectorXd u(2);
  RunTime when;
  EXPECT_TRUE(mailbox.Take(1, &u, &when));
  EXPECT_EQ(u, Vec(1, 2));
  EXPECT_EQ(when, arrival);
  EXPECT_EQ(mailbox.arrival(), arrival);
}

TEST(ControlMailboxTest, AWaitEndsAtItsDeadlineWithoutAnAnswer) {
  ControlMailbox mailbox(Vec(1.95, 1.71));
  EXPECT_FALSE(mailbox.WaitUntil(0, std::chrono::steady_clock::now() + 10ms));
  Eigen::VectorXd u;
  EXPECT_FALSE(mailbox.Take(0, &u));
  EXPECT_EQ(u, Vec(1.95, 1.71));  // the initial control is held
}

TEST(ControlMailboxTest, FollowsTheHoldsRules) {
  ControlMailbox mailbox(Vec(0, 0));
  EXPECT_EQ(mailbox.Put(2, Eigen::VectorXd::Zero(3)), ControlHold::Verdict::kMalformed);
  EXPECT_EQ(mailbox.Put(2, Vec(1, 1)), ControlHold::Verdict::kHeld);
  EXPECT_EQ(mailbox.Put(2, Vec(2, 2)), ControlHold::Verdict::kRepeat);
  EXPECT_EQ(mailbox.Put(1, Vec(3, 3)), ControlHold::Verdict::kOvertaken);
  EXPECT_EQ(mailbox.malformed(), 1);
  EXPECT_EQ(mailbox.repeats(), 1);
  Eigen::VectorXd u;
  EXPECT_TRUE(mailbox.Take(2, &u));
  EXPECT_EQ(u, Vec(1, 1));
  // Already answered: no wait.
  EXPECT_TRUE(mailbox.WaitUntil(2, std::chrono::steady_clock::now()));
}

}  // namespace
}  // namespace neurodmc::plant
