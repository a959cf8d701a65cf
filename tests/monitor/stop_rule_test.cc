#include "tools/monitor/stop_rule.h"

#include <gtest/gtest.h>

#include "tests/monitor/monitor_test_support.h"

namespace neurodmc::monitor {
namespace {

using testing::Feed;
using testing::MakeControlAction;
using testing::MakeDisturbance;
using testing::MakeMeasurement;
using testing::MakeStatus;
using testing::SmallShape;
using Verdict = StopRule::Verdict;

TEST(StopRuleTest, WithoutLimitsTheRunGoesOn) {
  Monitor hub({"a", false, SmallShape()}, nullptr);
  for (std::uint64_t k = 0; k < 10; ++k) Feed(hub, k);
  StopRule rule({});
  EXPECT_EQ(rule.Check(hub, 0.0), Verdict::kGoOn);
  EXPECT_EQ(rule.Check(hub, 1e9), Verdict::kGoOn);
}

TEST(StopRuleTest, StopsWhenTheDurationHasPassed) {
  Monitor hub({"a", false, SmallShape()}, nullptr);
  StopRule rule({0, 2.5, 5.0});
  EXPECT_EQ(rule.Check(hub, 0.0), Verdict::kGoOn);
  EXPECT_EQ(rule.Check(hub, 2.4), Verdict::kGoOn);
  EXPECT_EQ(rule.Check(hub, 2.5), Verdict::kDurationPassed);
}

TEST(StopRuleTest, StopsOnceTheSamplesAreInAndJoined) {
  Monitor hub({"a", false, SmallShape()}, nullptr);
  StopRule rule({5, 0.0, 5.0});
  for (std::uint64_t k = 0; k < 4; ++k) Feed(hub, k);
  EXPECT_EQ(rule.Check(hub, 1.0), Verdict::kGoOn);  // 4 of 5
  Feed(hub, 4);
  EXPECT_EQ(rule.Check(hub, 1.2), Verdict::kSamplesJoined);
}

TEST(StopRuleTest, WaitsForTheLastSamplesTopicsButNotForLaterSamples) {
  Monitor hub({"a", false, SmallShape()}, nullptr);
  StopRule rule({5, 0.0, 2.0});
  for (std::uint64_t k = 0; k < 4; ++k) Feed(hub, k);
  hub.Receive(MakeMeasurement("a", 4));  // the 5th sample, its other topics on their way
  EXPECT_EQ(rule.Check(hub, 1.0), Verdict::kGoOn);
  hub.Receive(MakeMeasurement("a", 5));  // after the mark: not waited for
  EXPECT_EQ(rule.Check(hub, 2.9), Verdict::kGoOn);
  hub.Receive(MakeDisturbance("a", 4));
  hub.Receive(MakeControlAction("a", 4));
  EXPECT_EQ(rule.Check(hub, 2.95), Verdict::kGoOn);
  hub.Receive(MakeStatus("a", 4));
  EXPECT_EQ(rule.Check(hub, 2.99), Verdict::kSamplesJoined);
}

TEST(StopRuleTest, GivesUpOnTheLastSamplesAfterTheLinger) {
  Monitor hub({"a", false, SmallShape()}, nullptr);
  StopRule rule({2, 0.0, 2.0});
  Feed(hub, 0);
  hub.Receive(MakeMeasurement("a", 1));             // its status never comes
  EXPECT_EQ(rule.Check(hub, 1.0), Verdict::kGoOn);  // the linger starts here
  EXPECT_EQ(rule.Check(hub, 2.9), Verdict::kGoOn);
  EXPECT_EQ(rule.Check(hub, 3.0), Verdict::kLingerPassed);
}

TEST(StopRuleTest, CountsEveryLoopWithAllLoops) {
  Monitor hub({"", true, SmallShape()}, nullptr);
  StopRule rule({4, 0.0, 5.0});
  for (std::uint64_t k = 0; k < 2; ++k) {
    Feed(hub, k);
    hub.Receive(MakeMeasurement("b", k));
  }
  // 4 samples over two loops; loop b's statuses have not come.
  EXPECT_EQ(rule.Check(hub, 0.0), Verdict::kGoOn);
  for (std::uint64_t k = 0; k < 2; ++k) {
    hub.Receive(MakeDisturbance("b", k));
    hub.Receive(MakeControlAction("b", k));
    hub.Receive(MakeStatus("b", k));
  }
  EXPECT_EQ(rule.Check(hub, 0.1), Verdict::kSamplesJoined);
}

}  // namespace
}  // namespace neurodmc::monitor
