// neurodmc-bench-repair's trial: without loss every sample of a burst arrives and nothing
// is dropped; with loss the link really drops packets. How long the repair takes is the
// benchmark's figure, never a pass/fail test (and Fast DDS 2.9 does not always finish it
// within a bound: the README's Speed section). A process of its own: a trial switches
// intra-process delivery off for the whole process.
#include <gtest/gtest.h>

#include <chrono>

#include "tests/support/test_domain.h"
#include "tools/bench/lossy_repair.h"

namespace neurodmc::bench {
namespace {

TEST(RepairTrial, ALosslessLinkDeliversEverySampleAndDropsNothing) {
  RepairTrialOptions options;
  options.domain = neurodmc::testing::TestDomain();
  options.loops = 20;
  options.rounds = 3;
  options.loss = 0.0;
  options.timeout = std::chrono::seconds(20);
  const RepairTrial trial = RunRepairTrial(options);
  EXPECT_TRUE(trial.complete);
  EXPECT_EQ(trial.received, 60);
  EXPECT_EQ(trial.dropped, 0);
}

TEST(RepairTrial, ALossyLinkDropsPackets) {
  RepairTrialOptions options;
  options.domain = neurodmc::testing::TestDomain(1);
  options.loops = 1;
  options.rounds = 40;
  options.loss = 0.25;
  options.timeout = std::chrono::seconds(20);
  const RepairTrial trial = RunRepairTrial(options);
  EXPECT_GT(trial.dropped, 0) << "the link lost nothing: the trial would measure nothing";
  EXPECT_EQ(trial.complete, trial.received == 40);
}

}  // namespace
}  // namespace neurodmc::bench
