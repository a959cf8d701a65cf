// The seeded fault of each sample: the shares asked for, the same fates for the same seed.
#include "tools/relay/fault_schedule.h"

#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "common/config_error.h"

namespace neurodmc::relay {
namespace {

std::vector<Fate> Draw(const FaultSpec& spec, std::uint64_t stream, int n) {
  FaultSchedule schedule(spec, stream);
  std::vector<Fate> fates;
  for (int i = 0; i < n; ++i) fates.push_back(schedule.Next());
  return fates;
}

FaultSpec Lossy() {
  FaultSpec spec;
  spec.loss = 0.1;
  spec.duplicate = 0.05;
  spec.reorder = 0.05;
  spec.delay = 0.05;
  return spec;
}

TEST(FaultScheduleTest, DrawsEachFaultAtItsShare) {
  const int n = 100000;
  std::map<Fate, int> count;
  for (Fate f : Draw(Lossy(), 1, n)) ++count[f];
  // Binomial standard deviations at these shares are below 0.1 %: 0.5 % is > 5 of them.
  EXPECT_NEAR(count[Fate::kDrop] / double(n), 0.10, 0.005);
  EXPECT_NEAR(count[Fate::kDuplicate] / double(n), 0.05, 0.005);
  EXPECT_NEAR(count[Fate::kReorder] / double(n), 0.05, 0.005);
  EXPECT_NEAR(count[Fate::kDelay] / double(n), 0.05, 0.005);
  EXPECT_NEAR(count[Fate::kForward] / double(n), 0.75, 0.005);
}

TEST(FaultScheduleTest, TheSameSeedAndStreamGiveTheSameFatesAndOthersDiffer) {
  EXPECT_EQ(Draw(Lossy(), 1, 1000), Draw(Lossy(), 1, 1000));
  EXPECT_NE(Draw(Lossy(), 1, 1000), Draw(Lossy(), 2, 1000));  // another path
  FaultSpec other = Lossy();
  other.seed = 2;
  EXPECT_NE(Draw(Lossy(), 1, 1000), Draw(other, 1, 1000));
}

TEST(FaultScheduleTest, ACleanSpecForwardsEverything) {
  for (Fate f : Draw(FaultSpec{}, 1, 10000)) EXPECT_EQ(f, Fate::kForward);
}

TEST(FaultScheduleTest, HoldsAReorderedSampleForOneAndADelayedOneForItsSamples) {
  FaultSpec spec = Lossy();
  spec.delay_samples = 3;
  const FaultSchedule schedule(spec, 1);
  EXPECT_EQ(schedule.HoldFor(Fate::kReorder), 1);
  EXPECT_EQ(schedule.HoldFor(Fate::kDelay), 3);
  EXPECT_EQ(schedule.HoldFor(Fate::kForward), 0);
  EXPECT_EQ(schedule.HoldFor(Fate::kDrop), 0);
}

TEST(FaultScheduleTest, ValidateRefusesImpossibleSpecsNamingTheOption) {
  EXPECT_NO_THROW(Validate(Lossy()));
  FaultSpec negative;
  negative.loss = -0.1;
  EXPECT_THROW(Validate(negative), config::ConfigError);
  FaultSpec too_much;
  too_much.loss = 0.6;
  too_much.duplicate = 0.5;
  try {
    Validate(too_much);
    ADD_FAILURE() << "shares adding up to 1.1 were taken";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--loss"), std::string::npos) << e.what();
  }
  FaultSpec no_delay;
  no_delay.delay_samples = 0;
  EXPECT_THROW(Validate(no_delay), config::ConfigError);
}

}  // namespace
}  // namespace neurodmc::relay
