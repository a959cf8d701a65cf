#include "tools/replay/replay_inbox.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

namespace neurodmc::replay {
namespace {

using namespace std::chrono_literals;

TEST(ReplayInboxTest, KeepsTheFirstControlOfEachSampleAndCountsTheRepeats) {
  ReplayInbox inbox;
  inbox.PutControl(3, {1.0, 2.0});
  inbox.PutControl(3, {9.0, 9.0});  // the answer to a re-offer of 3
  ASSERT_TRUE(inbox.Control(3));
  EXPECT_EQ(*inbox.Control(3), (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(inbox.repeats(), 1u);
  EXPECT_FALSE(inbox.Control(4));
}

TEST(ReplayInboxTest, KeepsWhatTheComparisonJudgesEvenAMalformedControl) {
  ReplayInbox inbox;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  inbox.PutControl(0, {nan});
  inbox.PutControl(1, {1.0, 2.0, 3.0});
  EXPECT_TRUE(inbox.Answered(1, false));
  EXPECT_EQ(inbox.Control(1)->size(), 3u);
  EXPECT_TRUE(std::isnan(inbox.Control(0)->front()));
}

TEST(ReplayInboxTest, AStatusAnswersOnlyASampleThatAStatusMayAnswer) {
  ReplayInbox inbox;
  inbox.PutStatus(5);
  EXPECT_FALSE(inbox.Answered(5, false));
  EXPECT_TRUE(inbox.Answered(5, true));
  EXPECT_TRUE(inbox.Answered(4, true));
  EXPECT_FALSE(inbox.Answered(6, true));
  inbox.PutControl(7, {0.0});
  EXPECT_TRUE(inbox.Answered(6, false));  // a later control answers the earlier samples
  inbox.PutControl(2, {0.0});             // an old one does not move the newest back
  EXPECT_FALSE(inbox.Answered(8, false));
  EXPECT_TRUE(inbox.Answered(7, false));
}

TEST(ReplayInboxTest, AWaiterWakesWhenTheListenerPutsTheAnswer) {
  ReplayInbox inbox;
  EXPECT_FALSE(inbox.WaitForAnswer(0, false, std::chrono::steady_clock::now() + 10ms));
  std::thread listener([&] {
    inbox.PutStatus(0);
    inbox.PutControl(1, {4.0});
  });
  const bool answered = inbox.WaitForAnswer(1, false, std::chrono::steady_clock::now() + 30s);
  listener.join();
  EXPECT_TRUE(answered);
}

}  // namespace
}  // namespace neurodmc::replay
