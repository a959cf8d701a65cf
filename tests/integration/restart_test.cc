// kill -9 of the controller in the middle of a run: restarted from its weights file, the
// learning continues where the last checkpoint left it.
#include <gtest/gtest.h>

#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

TEST(RestartTest, ControllerKilledMidRunResumesFromItsCheckpoint) {
  const std::string folder = TestFolder("restart");
  const std::string weights = folder + "/weights.txt";
  const LoopCommand argv(TestDomain(), TestLoopId("restart"));
  const int cycles = 6;
  // Default transports: the restarted controller does not take the killed one's
  // shared-memory ports (idl/participant_id.h), which the plant still writes into.
  std::optional<process::ChildProcess> controller;
  controller.emplace(
      // Debug: the periodic "weights saved ... at sample N" line is logged at debug.
      argv("neurodmc-controller",
           {"--checkpoint", weights, "--checkpoint-every", "150", "--log-level", "debug"}),
      folder + "/controller_1.log");
  // Lockstep: the plant waits (re-offering its sample) while no controller answers, so
  // every cycle is complete and its ISE is the plant's own sum, whatever the kill lost.
  process::ChildProcess plant(
      argv("neurodmc-plant", {"--lockstep", "--cycles", std::to_string(cycles), "--timeout", "60",
                              "--summary", folder + "/plant.json"}),
      folder + "/plant.log");

  // Kill it once it has checkpointed in the middle of cycle 4.
  ASSERT_TRUE(
      WaitUntil([&] { return FileContains(folder + "/controller_1.log", "at sample 1050 "); }, 60s))
      << ReadFile(folder + "/controller_1.log") << ReadFile(folder + "/plant.log");
  EXPECT_EQ(controller->Kill(), 128 + 9);
  controller.emplace(argv("neurodmc-controller", {"--weights", weights, "--checkpoint", weights}),
                     folder + "/controller_2.log");

  const auto plant_code = plant.Wait(120s);
  ASSERT_TRUE(plant_code.has_value()) << ReadFile(folder + "/plant.log");
  EXPECT_EQ(*plant_code, 0) << ReadFile(folder + "/plant.log");
  EXPECT_EQ(controller->Stop(), 0);
  EXPECT_TRUE(FileContains(folder + "/controller_2.log", "weights loaded from " + weights));

  const std::vector<double> killed = CycleTotals(ReadJson(folder + "/plant.json"));
  const std::vector<double> uninterrupted =
      CycleTotals(InProcessTraining(folder + "/in_process", cycles));
  ASSERT_EQ(killed.size(), static_cast<std::size_t>(cycles));
  ASSERT_EQ(uninterrupted.size(), killed.size());
  // Before the kill: the uninterrupted run, to the wire's round-off.
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(killed[c], uninterrupted[c], kWireRoundOff * uninterrupted[c]) << "cycle " << c + 1;
  }
  // After it the network has lost only the training since its checkpoint (up to the kill):
  // the next cycles stay within 20 % of the uninterrupted run (measured 1.3 % and 1.1 %). A
  // controller started afresh at the kill is far above it: 66.6 against 14.9 in cycle 5, and
  // 19.9 against 13.8 in cycle 6.
  for (int c = 4; c < cycles; ++c) {
    EXPECT_LT(killed[c], 1.2 * uninterrupted[c]) << "cycle " << c + 1;
  }
  std::cout << "cycle ISE killed at sample 1050+ / uninterrupted:";
  for (int c = 0; c < cycles; ++c) std::cout << " " << killed[c] << "/" << uninterrupted[c];
  std::cout << "\n";
}

}  // namespace
}  // namespace neurodmc::testing
