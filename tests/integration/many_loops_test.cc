// Eight loops on one domain, served by one controller process (one DMC + network per loop id):
// each loop must come out exactly as if it had run alone.
#include <filesystem>
#include <memory>

#include <gtest/gtest.h>

#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

TEST(ManyLoopsTest, EightLoopsOnOneDomainEachEqualTheLoopRunAlone) {
  constexpr int kLoops = 8;
  constexpr int kCycles = 2;
  constexpr int kCycleSamples = 300;
  const std::string folder = TestFolder("many_loops");
  const int domain = TestDomain();
  const std::string common_domain = std::to_string(domain);
  std::vector<std::string> loops;
  for (int i = 0; i < kLoops; ++i) loops.push_back(TestLoopId("loop" + std::to_string(i)));

  process::ChildProcess monitor(
      {Binary("neurodmc-monitor"), "--config", WoodBerryScenario(), "--domain", common_domain,
       "--all-loops", "--samples", std::to_string(kLoops * kCycles * kCycleSamples),
       "--cycle-samples", std::to_string(kCycleSamples), "--db", folder + "/log.sqlite", "--out",
       folder + "/plots", "--no-plots", "--view", "none", "--ready-file", folder + "/ready"},
      folder + "/monitor.log");
  std::vector<std::string> controller_argv{Binary("neurodmc-controller"), "--config",
                                           WoodBerryScenario(), "--domain", common_domain,
                                           "--checkpoint", folder + "/weights-{loop}.txt",
                                           "--checkpoint-every", "0"};
  for (const std::string& loop : loops) controller_argv.insert(controller_argv.end(), {"--loop", loop});
  process::ChildProcess controller(controller_argv, folder + "/controller.log");
  ASSERT_TRUE(WaitUntil([&] { return std::filesystem::exists(folder + "/ready"); }, 30s))
      << ReadFile(folder + "/monitor.log") << ReadFile(folder + "/controller.log");

  std::vector<std::unique_ptr<process::ChildProcess>> plants;
  for (const std::string& loop : loops) {
    plants.push_back(std::make_unique<process::ChildProcess>(
        LoopCommand(domain, loop)("neurodmc-plant", {"--lockstep", "--cycles", std::to_string(kCycles),
                                                    "--wait-readers", "2"}),
        folder + "/plant-" + loop + ".log"));
  }
  for (std::size_t i = 0; i < plants.size(); ++i) {
    EXPECT_EQ(plants[i]->Wait(180s).value_or(-1), 0) << ReadFile(folder + "/plant-" + loops[i] + ".log");
  }
  EXPECT_EQ(monitor.Wait(60s).value_or(-1), 0) << ReadFile(folder + "/monitor.log");
  EXPECT_EQ(controller.Stop(), 0) << ReadFile(folder + "/controller.log");  // saves the weights

  const nlohmann::json reference = InProcessTraining(folder + "/in_process", kCycles);
  const std::vector<double> reference_weights =
      NumbersAfterHeader(folder + "/in_process/wb_train/final_weights.txt");
  ASSERT_FALSE(reference_weights.empty());
  for (const std::string& loop : loops) {
    const nlohmann::json summary = ReadJson(folder + "/plots/" + loop + "/summary.json");
    ASSERT_TRUE(summary.is_object()) << loop << ": no summary\n" << ReadFile(folder + "/monitor.log");
    // A sample of another loop reaching this loop's DMC would change these numbers (or be
    // rejected as a duplicate or out of order).
    EXPECT_LE(MaxRelativeDifference(IsePerCycle(summary), IsePerCycle(reference)), kWireRoundOff)
        << loop << ": " << summary["ise_per_cycle"] << " vs " << reference["ise_per_cycle"];
    EXPECT_EQ(summary["rejected"].get<long>(), 0) << loop;
    EXPECT_EQ(summary["samples"].get<long>(), kCycles * kCycleSamples) << loop;
    EXPECT_LE(MaxRelativeDifference(NumbersAfterHeader(folder + "/weights-" + loop + ".txt"),
                                    reference_weights),
              kWireRoundOff)
        << loop;
  }
}

}  // namespace
}  // namespace neurodmc::testing
