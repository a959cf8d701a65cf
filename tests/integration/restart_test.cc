// kill -9 of the controller in the middle of a run: restarted from its weights file, the
// learning continues where the last checkpoint left it.
#include <map>

#include <gtest/gtest.h>

#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

double Total(const nlohmann::json& ise) {
  double total = 0;
  for (double v : ise) total += v;
  return total;
}

TEST(RestartTest, ControllerKilledMidRunResumesFromItsCheckpoint) {
  const std::string folder = TestFolder("restart");
  const std::string weights = folder + "/weights.txt";
  const std::string loop = TestLoopId("restart");
  const LoopCommand argv(TestDomain(), loop);
  const int cycles = 8, cycle_samples = 300;
  // UDP only: a process killed with -9 leaves no shared-memory port behind.
  const std::string ready = folder + "/monitor.ready";
  process::ChildProcess monitor(
      argv("neurodmc-monitor", {"--db", folder + "/log.sqlite", "--out", folder + "/plots",
                                "--samples", std::to_string(cycles * cycle_samples),
                                "--cycle-samples", std::to_string(cycle_samples), "--udp",
                                "--ready-file", ready}),
      folder + "/monitor.log");
  std::optional<process::ChildProcess> controller;
  controller.emplace(argv("neurodmc-controller", {"--checkpoint", weights, "--checkpoint-every",
                                                  "150", "--udp"}),
                     folder + "/controller_1.log");
  ASSERT_TRUE(WaitUntil([&] { return std::filesystem::exists(ready); }, 30s))
      << ReadFile(folder + "/monitor.log");
  process::ChildProcess plant(argv("neurodmc-plant", {"--lockstep", "--cycles", std::to_string(cycles),
                                                      "--wait-readers", "2", "--timeout", "60",
                                                      "--udp"}),
                              folder + "/plant.log");

  // Kill it once it has checkpointed in the middle of cycle 4.
  ASSERT_TRUE(WaitUntil([&] { return FileContains(folder + "/controller_1.log", "at sample 1050 "); },
                        60s))
      << ReadFile(folder + "/controller_1.log") << ReadFile(folder + "/plant.log");
  EXPECT_EQ(controller->Kill(), 128 + 9);
  controller.emplace(argv("neurodmc-controller", {"--weights", weights, "--checkpoint", weights,
                                                  "--udp"}),
                     folder + "/controller_2.log");

  const auto plant_code = plant.Wait(120s);
  ASSERT_TRUE(plant_code.has_value()) << ReadFile(folder + "/plant.log");
  EXPECT_EQ(*plant_code, 0) << ReadFile(folder + "/plant.log");
  EXPECT_EQ(monitor.Wait(30s).value_or(-1), 0) << ReadFile(folder + "/monitor.log");
  EXPECT_EQ(controller->Stop(), 0);
  EXPECT_TRUE(FileContains(folder + "/controller_2.log", "weights loaded from " + weights));

  const nlohmann::json summary = ReadJson(folder + "/plots/summary.json");
  // The cycle of the kill may lack a sample (killed between a control and its status), so
  // the monitor leaves it out; every other cycle is there.
  std::map<int, double> ise;
  for (std::size_t i = 0; i < summary["cycles"].size(); ++i) {
    ise[summary["cycles"][i].get<int>()] = Total(summary["ise_per_cycle"][i]);
  }
  for (int c : {1, 2, 3, 5, 6, 7, 8}) ASSERT_TRUE(ise.count(c)) << "cycle " << c << ": " << summary;
  // Cycle 1 is the untrained network. A controller that started afresh after the kill
  // would be back near it in cycle 5; one that resumed stays well below it.
  for (int c = 5; c <= cycles; ++c) {
    EXPECT_LT(ise[c], 0.5 * ise[1]) << "cycle " << c << ": " << summary;
  }
}

}  // namespace
}  // namespace neurodmc::testing
