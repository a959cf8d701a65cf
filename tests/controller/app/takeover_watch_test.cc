#include "controller/app/takeover_watch.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace neurodmc::controller {
namespace {

using namespace std::chrono_literals;
using Clock = TakeoverWatch::Clock;

const Clock::time_point kFirstOffer{Clock::duration(1'000'000'000)};

TEST(TakeoverWatchTest, WaitsForThePrimaryAndIsOverdueOnlyAfterTheTimeout) {
  TakeoverWatch watch(2ms);
  watch.PrimaryAnswered(4);
  ASSERT_TRUE(watch.Await(5, kFirstOffer));
  EXPECT_EQ(watch.awaited(), 5u);
  EXPECT_EQ(watch.deadline(), kFirstOffer + 2ms);
  EXPECT_FALSE(watch.Overdue(kFirstOffer + 1999us));
  EXPECT_TRUE(watch.Overdue(kFirstOffer + 2ms));
}

TEST(TakeoverWatchTest, ThePrimarysAnswerClearsTheWaitInEitherOrder) {
  TakeoverWatch watch(2ms);
  watch.PrimaryAnswered(0);
  ASSERT_TRUE(watch.Await(1, kFirstOffer));
  watch.PrimaryAnswered(1);  // after the standby's own answer
  EXPECT_FALSE(watch.Overdue(kFirstOffer + 1s));
  EXPECT_FALSE(watch.deadline());
  watch.PrimaryAnswered(2);                        // before it
  EXPECT_FALSE(watch.Await(2, kFirstOffer + 1s));  // nothing to wait for
  EXPECT_FALSE(watch.Overdue(kFirstOffer + 2s));
}

TEST(TakeoverWatchTest, APrimaryThatWentOnPastTheSampleAnsweredIt) {
  TakeoverWatch watch(2ms);
  watch.PrimaryAnswered(0);
  ASSERT_TRUE(watch.Await(3, kFirstOffer));
  watch.PrimaryAnswered(7);  // it answered a later sample: the plant moved on
  EXPECT_FALSE(watch.Overdue(kFirstOffer + 1s));
  EXPECT_FALSE(watch.Await(6, kFirstOffer + 1s));
}

TEST(TakeoverWatchTest, NeverTakesOverAPrimaryItHasNotHeard) {
  TakeoverWatch watch(2ms);
  EXPECT_FALSE(watch.Await(0, kFirstOffer));  // the primary may still be listening (--listen)
  EXPECT_FALSE(watch.Overdue(kFirstOffer + 1s));
  watch.PrimaryAnswered(0);
  EXPECT_TRUE(watch.Await(1, kFirstOffer + 1s));
  EXPECT_TRUE(watch.Overdue(kFirstOffer + 1s + 2ms));
}

TEST(TakeoverWatchTest, AReofferKeepsTheFirstDeadline) {
  TakeoverWatch watch(2ms);
  watch.PrimaryAnswered(0);
  ASSERT_TRUE(watch.Await(1, kFirstOffer));
  ASSERT_TRUE(watch.Await(1, kFirstOffer + 1ms));  // the same sample offered again
  EXPECT_EQ(watch.deadline(), kFirstOffer + 2ms);
  watch.PrimaryAnswered(1);
  ASSERT_TRUE(watch.Await(2, kFirstOffer + 5ms));  // the next sample: its own deadline
  EXPECT_EQ(watch.deadline(), kFirstOffer + 7ms);
}

TEST(TakeoverWatchTest, ALaterSampleDoesNotPushTheDeadlineOfAnEarlierOne) {
  TakeoverWatch watch(30ms);  // longer than a period of 20 ms
  watch.PrimaryAnswered(0);
  ASSERT_TRUE(watch.Await(1, kFirstOffer));
  ASSERT_TRUE(watch.Await(2, kFirstOffer + 20ms));
  EXPECT_EQ(watch.awaited(), 2u);
  EXPECT_EQ(watch.deadline(), kFirstOffer + 30ms) << "the primary is late on sample 1";
  watch.PrimaryAnswered(1);  // late, but alive: sample 2's own time runs
  EXPECT_EQ(watch.deadline(), kFirstOffer + 50ms);
  watch.PrimaryAnswered(2);
  EXPECT_FALSE(watch.deadline());
}

TEST(TakeoverWatchTest, ANewRunForgetsTheOldNumbering) {
  TakeoverWatch watch(2ms);
  watch.PrimaryAnswered(500);
  watch.NewRun();
  EXPECT_FALSE(watch.primary_answered());
  EXPECT_TRUE(watch.Await(0, kFirstOffer)) << "sample 0 of a new run is not answered by sample 500";
  watch.Clear();
  EXPECT_FALSE(watch.Overdue(kFirstOffer + 1s));
}

TEST(TakeoverWatchTest, RefusesATimeoutThatIsNotPositive) {
  EXPECT_THROW(TakeoverWatch(0ms), std::invalid_argument);
  EXPECT_THROW(TakeoverWatch(-1ms), std::invalid_argument);
}

}  // namespace
}  // namespace neurodmc::controller
