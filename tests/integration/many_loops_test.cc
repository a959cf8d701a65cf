// Eight loops on one domain, served by one controller process (one DMC + network per loop id):
// each loop must come out exactly as if it had run alone.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <sstream>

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

  std::vector<std::string> controller_argv{Binary("neurodmc-controller"),
                                           "--config",
                                           WoodBerryScenario(),
                                           "--domain",
                                           common_domain,
                                           "--checkpoint",
                                           folder + "/weights-{loop}.txt",
                                           "--checkpoint-every",
                                           "0"};
  for (const std::string& loop : loops)
    controller_argv.insert(controller_argv.end(), {"--loop", loop});
  process::ChildProcess controller(controller_argv, folder + "/controller.log");
  // The plants wait for the controller's readers (and the first control) themselves.

  std::vector<std::unique_ptr<process::ChildProcess>> plants;
  for (const std::string& loop : loops) {
    plants.push_back(std::make_unique<process::ChildProcess>(
        LoopCommand(domain, loop)("neurodmc-plant",
                                  {"--lockstep", "--cycles", std::to_string(kCycles), "--summary",
                                   folder + "/plant-" + loop + ".json"}),
        folder + "/plant-" + loop + ".log"));
  }
  for (std::size_t i = 0; i < plants.size(); ++i) {
    EXPECT_EQ(plants[i]->Wait(180s).value_or(-1), 0)
        << ReadFile(folder + "/plant-" + loops[i] + ".log");
  }
  EXPECT_EQ(controller.Stop(), 0) << ReadFile(folder + "/controller.log");  // saves the weights
  const std::string controller_log = ReadFile(folder + "/controller.log");

  const nlohmann::json reference = InProcessTraining(folder + "/in_process", kCycles);
  const std::vector<double> reference_weights =
      NumbersAfterHeader(folder + "/in_process/wb_train/final_weights.txt");
  ASSERT_FALSE(reference_weights.empty());
  for (const std::string& loop : loops) {
    // The plant's own ISE of its loop (a monitor of all eight lockstep loops at once fell
    // behind and lost samples when the plants exited: it is not what is tested here).
    const nlohmann::json summary = ReadJson(folder + "/plant-" + loop + ".json");
    ASSERT_TRUE(summary.is_object()) << loop << ": no summary";
    // A sample of another loop reaching this loop's DMC would change these numbers (or be
    // rejected as a duplicate or out of order).
    EXPECT_LE(MaxRelativeDifference(IsePerCycle(summary), IsePerCycle(reference)), kWireRoundOff)
        << loop << ": " << summary["ise_per_cycle"] << " vs " << reference["ise_per_cycle"];
    EXPECT_EQ(summary["publications"].get<long>(), kCycles * kCycleSamples) << loop;
    EXPECT_NE(controller_log.find("loop '" + loop + "': stopped after " +
                                  std::to_string(kCycles * kCycleSamples) + " samples ("),
              std::string::npos)
        << controller_log;
    EXPECT_LE(MaxRelativeDifference(NumbersAfterHeader(folder + "/weights-" + loop + ".txt"),
                                    reference_weights),
              kWireRoundOff)
        << loop;
  }
  // The one kind of rejection a loop may see: a lockstep plant offering a sample again because
  // no answer came within a second. Usually it is the handshake's sample 0 (its answer went out
  // before the controller's writer had matched that plant's reader); on a loaded machine it
  // can be a later sample whose control a reliable writer is still repairing. It is answered
  // with the held MVs and not used twice: the ISE, the weights and the sample counts above
  // equal the loop run alone. Any other rejection (out of order, malformed, another loop's
  // sample) fails.
  std::istringstream lines(controller_log);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("rejected:") != std::string::npos) {
      EXPECT_NE(line.find(" rejected: duplicate sequence number"), std::string::npos) << line;
    }
  }
}

}  // namespace
}  // namespace neurodmc::testing
