// SilenceWatch on a clock of the test's making: the period it learns, the moment a loop
// counts as silent, one report per silence, and no report after the run ended.
#include "controller/app/silence_watch.h"

#include <gtest/gtest.h>

namespace neurodmc::controller {
namespace {

using Clock = SilenceWatch::Clock;
using std::chrono::milliseconds;
using std::chrono::seconds;

const Clock::time_point kStart = Clock::time_point(seconds(1000));

TEST(SilenceWatchTest, NothingIsSilentBeforeAPeriodIsKnown) {
  SilenceWatch watch;
  EXPECT_FALSE(watch.SilentAt());
  EXPECT_FALSE(watch.BecameSilent(kStart + seconds(100)));
  watch.Arrived(kStart);
  EXPECT_FALSE(watch.SilentAt());  // one arrival: no interval yet
  EXPECT_FALSE(watch.BecameSilent(kStart + seconds(100)));
}

TEST(SilenceWatchTest, ASilenceOfTwoPeriodsIsReportedOnceAndItsEndIsTold) {
  SilenceWatch watch;
  for (int k = 0; k <= 10; ++k) {
    const SilenceWatch::Arrival arrival = watch.Arrived(kStart + k * seconds(3));
    EXPECT_FALSE(arrival.silence_ended);
    EXPECT_EQ(arrival.armed, k == 1) << k;  // the second arrival gives the first SilentAt
  }
  EXPECT_EQ(watch.period(), seconds(3));
  const Clock::time_point last = kStart + seconds(30);
  ASSERT_TRUE(watch.SilentAt());
  EXPECT_EQ(*watch.SilentAt(), last + seconds(6));
  EXPECT_FALSE(watch.BecameSilent(last + milliseconds(5999)));
  EXPECT_TRUE(watch.BecameSilent(last + seconds(6)));
  EXPECT_FALSE(watch.BecameSilent(last + seconds(9)));  // once per silence
  EXPECT_FALSE(watch.SilentAt());
  EXPECT_EQ(watch.SilentFor(last + seconds(9)), seconds(9));
  const SilenceWatch::Arrival back = watch.Arrived(last + seconds(20));
  ASSERT_TRUE(back.silence_ended);
  EXPECT_EQ(*back.silence_ended, seconds(20));
  EXPECT_TRUE(back.armed);
  EXPECT_EQ(watch.period(), seconds(3));  // the silence is not an interval
  EXPECT_TRUE(watch.SilentAt());
}

TEST(SilenceWatchTest, AFastLoopIsSilentOnlyAfterTheMinimum) {
  SilenceWatch watch;
  for (int k = 0; k <= 20; ++k) watch.Arrived(kStart + k * milliseconds(10));
  const Clock::time_point last = kStart + milliseconds(200);
  EXPECT_EQ(*watch.SilentAt(), last + SilenceWatch::kMinimumSilence);
  EXPECT_FALSE(watch.BecameSilent(last + milliseconds(500)));  // 50 periods, but a pause
  EXPECT_TRUE(watch.BecameSilent(last + SilenceWatch::kMinimumSilence));
}

TEST(SilenceWatchTest, ThePeriodFollowsAChangeAndALateSampleMovesItLittle) {
  SilenceWatch watch;
  Clock::time_point t = kStart;
  for (int k = 0; k < 10; ++k) watch.Arrived(t += seconds(1));
  watch.Arrived(t += seconds(4));  // one late sample
  EXPECT_LT(watch.period(), milliseconds(1500));
  for (int k = 0; k < 40; ++k) watch.Arrived(t += seconds(5));
  EXPECT_GT(watch.period(), milliseconds(4900));
}

TEST(SilenceWatchTest, AfterTheRunEndsNothingIsSilentUntilTheNextRun) {
  SilenceWatch watch;
  for (int k = 0; k <= 5; ++k) watch.Arrived(kStart + k * seconds(1));
  watch.Stop();
  EXPECT_FALSE(watch.SilentAt());
  EXPECT_FALSE(watch.BecameSilent(kStart + seconds(60)));
  const SilenceWatch::Arrival next_run = watch.Arrived(kStart + seconds(120));
  EXPECT_FALSE(next_run.silence_ended);  // a new run: no silence to end
  EXPECT_TRUE(next_run.armed);
  EXPECT_EQ(watch.period(), seconds(1));  // the gap between runs is no interval
  EXPECT_EQ(*watch.SilentAt(), kStart + seconds(122));
}

}  // namespace
}  // namespace neurodmc::controller
