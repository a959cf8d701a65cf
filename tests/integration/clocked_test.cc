// Clocked mode: the controller runs on its own period against a plant that publishes ten
// times per period, uses the newest samples, and holds the MVs once they are too old.
#include <gtest/gtest.h>

#include <algorithm>

#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

TEST(ClockedTest, LearnsAgainstAPlantPublishingTenTimesPerPeriodAndHoldsOnStaleInputs) {
  const std::string folder = TestFolder("clocked");
  const int domain = TestDomain();
  const LoopCommand command(domain, TestLoopId("clocked"));
  // ×9000: one 3-min control period is 20 ms of wall clock, one publication 2 ms. The age
  // limit is two periods (the default).
  process::ChildProcess controller(
      command("neurodmc-controller",
              {"--clocked", "--time-scale", "9000", "--checkpoint-every", "0"}),
      folder + "/controller.log");
  process::ChildProcess plant(
      command("neurodmc-plant", {"--time-scale", "9000", "--substeps", "10", "--cycles", "3",
                                 "--summary", folder + "/plant.json"}),
      folder + "/plant.log");
  ASSERT_EQ(plant.Wait(120s).value_or(-1), 0)
      << ReadFile(folder + "/plant.log") << ReadFile(folder + "/controller.log");
  const nlohmann::json summary = ReadJson(folder + "/plant.json");
  ASSERT_EQ(summary["publications"].get<long>(), 3 * 300 * 10) << summary;
  const std::vector<double> cycle_ise = CycleTotals(summary);
  ASSERT_EQ(cycle_ise.size(), 3u) << summary;
  // Learning works on the clock, if more slowly than in lockstep (68.3, 24.8, 18.0, 16.2):
  // samples taken between the plant's instants and a tick that jitters with the machine's
  // load make ΔU_d noisier (measured 72 → 34 → 32 quiet, 72 → 49 → 43 under load).
  EXPECT_LT(std::min(cycle_ise[1], cycle_ise[2]), 0.75 * cycle_ise[0]) << summary;

  // The plant has stopped: two periods later every tick must hold the MVs.
  EXPECT_TRUE(
      WaitUntil([&] { return FileContains(folder + "/controller.log", "tick held the MVs"); }, 10s))
      << ReadFile(folder + "/controller.log");
  EXPECT_EQ(controller.Stop(), 0) << ReadFile(folder + "/controller.log");
  EXPECT_FALSE(FileContains(folder + "/controller.log", "not kept"))
      << ReadFile(folder + "/controller.log");
}

}  // namespace
}  // namespace neurodmc::testing
