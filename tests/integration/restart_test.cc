// kill -9 of the controller in lockstep, restarted on the same command line: with
// --checkpoint-every 1 it resumes from its checkpoint (the weights and the node's memory)
// and the run is the uninterrupted one; killed before its first checkpoint, it starts fresh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

// The last sample of the checkpoint in @p path (its "last_used" line); none while there is
// no checkpoint, or it holds none. The file is replaced by rename: it is whole or absent.
std::optional<std::uint64_t> LastUsed(const std::string& path) {
  const std::string text = ReadFile(path);
  const std::size_t at = text.find("\nlast_used ");
  if (at == std::string::npos) return std::nullopt;
  char* end = nullptr;
  const std::string value = text.substr(at + 11, text.find('\n', at + 1) - at - 11);
  const unsigned long long k = std::strtoull(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0') return std::nullopt;
  return k;
}

// Whether the killed-and-restarted run is the uninterrupted one (in-process, which the DDS
// loop equals to the wire's round-off): the ISE of every CV in every cycle, and the final
// weights, which every sample's learning has shaped.
void ExpectTheUninterruptedRun(const std::string& folder, const std::string& checkpoint,
                               int cycles) {
  const nlohmann::json reference = InProcessTraining(folder + "/in_process", cycles);
  const std::vector<double> killed = IsePerCycle(ReadJson(folder + "/plant.json"));
  const std::vector<double> uninterrupted = IsePerCycle(reference);
  ASSERT_EQ(killed.size(), 2u * static_cast<std::size_t>(cycles));
  ASSERT_EQ(uninterrupted.size(), killed.size());
  double largest = 0.0;
  for (std::size_t i = 0; i < killed.size(); ++i) {
    largest = std::max(largest, std::abs(killed[i] - uninterrupted[i]));
  }
  const double ise_difference = MaxRelativeDifference(killed, uninterrupted);
  EXPECT_LE(ise_difference, kWireRoundOff) << ReadFile(folder + "/plant.json");
  const std::vector<double> weights = NumbersAfterHeader(checkpoint);
  ASSERT_FALSE(weights.empty());
  const double weight_difference = MaxRelativeDifference(
      weights, NumbersAfterHeader(folder + "/in_process/wb_train/final_weights.txt"));
  EXPECT_LE(weight_difference, kWireRoundOff);
  std::cout << "killed-and-restarted vs uninterrupted: ISE per CV and cycle, max |difference| "
            << largest << " (relative " << ise_difference << "); final weights, relative "
            << weight_difference << "\n";
}

// Killed twice in the middle of a 6-cycle run (1800 samples), at whatever point of a sample
// the kill lands: before its checkpoint is written (the plant re-offers it, the restarted
// controller steps it), between the write and the answer (a re-offer of its last sample,
// answered again with the same control), or after the answer (it steps the next one).
TEST(RestartTest, ControllerKilledMidRunGoesOnExactlyFromItsCheckpoint) {
  const std::string folder = TestFolder("restart");
  const std::string checkpoint = folder + "/checkpoint.txt";
  const LoopCommand argv(TestDomain(), TestLoopId("restart"));
  const int cycles = 6;
  // The one command line, for the first start and both restarts.
  const std::vector<std::string> controller_argv =
      argv("neurodmc-controller", {"--checkpoint", checkpoint, "--checkpoint-every", "1"});
  std::optional<process::ChildProcess> controller;
  controller.emplace(controller_argv, folder + "/controller_1.log");
  // Lockstep: the plant waits (re-offering its sample every second) while no controller
  // answers, so that the run is the same whenever the controller dies. Default transports:
  // the restarted controller does not take the killed one's shared-memory ports
  // (idl/participant_id.h), which the plant still writes into.
  process::ChildProcess plant(
      argv("neurodmc-plant", {"--lockstep", "--cycles", std::to_string(cycles), "--timeout", "60",
                              "--summary", folder + "/plant.json"}),
      folder + "/plant.log");

  int run = 1;
  std::vector<std::uint64_t> killed_at;
  for (const std::uint64_t sample : {500u, 1050u}) {
    const std::string log = folder + "/controller_" + std::to_string(run) + ".log";
    ASSERT_TRUE(WaitUntil([&] { return LastUsed(checkpoint).value_or(0) >= sample; }, 60s))
        << ReadFile(log) << ReadFile(folder + "/plant.log");
    EXPECT_EQ(controller->Kill(), 128 + 9);
    killed_at.push_back(LastUsed(checkpoint).value_or(0));
    ++run;
    controller.emplace(controller_argv, folder + "/controller_" + std::to_string(run) + ".log");
  }

  const auto plant_code = plant.Wait(120s);
  ASSERT_TRUE(plant_code.has_value()) << ReadFile(folder + "/plant.log");
  EXPECT_EQ(*plant_code, 0) << ReadFile(folder + "/plant.log");
  EXPECT_EQ(controller->Stop(), 0);
  for (int restarted = 2; restarted <= run; ++restarted) {
    const std::string log = ReadFile(folder + "/controller_" + std::to_string(restarted) + ".log");
    const std::uint64_t at = killed_at[static_cast<std::size_t>(restarted - 2)];
    EXPECT_NE(log.find("resumed from " + checkpoint + " after sample " + std::to_string(at)),
              std::string::npos)
        << log;
  }
  std::cout << "killed after the checkpoints of samples " << killed_at[0] << " and " << killed_at[1]
            << "\n";
  ExpectTheUninterruptedRun(folder, checkpoint, cycles);
}

// Killed right after it started, before it wrote any checkpoint: the same command line
// starts it again, fresh, and the run is the uninterrupted one.
TEST(RestartTest, ControllerKilledBeforeItsFirstCheckpointComesBackOnTheSameCommandLine) {
  const std::string folder = TestFolder("restart_early");
  const std::string checkpoint = folder + "/checkpoint.txt";
  const LoopCommand argv(TestDomain(), TestLoopId("restart_early"));
  const int cycles = 1;
  const std::vector<std::string> controller_argv =
      argv("neurodmc-controller", {"--checkpoint", checkpoint, "--checkpoint-every", "1"});
  process::ChildProcess plant(
      argv("neurodmc-plant", {"--lockstep", "--cycles", std::to_string(cycles), "--timeout", "60",
                              "--summary", folder + "/plant.json"}),
      folder + "/plant.log");
  std::optional<process::ChildProcess> controller;
  controller.emplace(controller_argv, folder + "/controller_1.log");
  EXPECT_EQ(controller->Kill(), 128 + 9);
  ASSERT_FALSE(std::filesystem::exists(checkpoint)) << "killed too late for this test";
  controller.emplace(controller_argv, folder + "/controller_2.log");

  const auto plant_code = plant.Wait(120s);
  ASSERT_TRUE(plant_code.has_value()) << ReadFile(folder + "/plant.log");
  EXPECT_EQ(*plant_code, 0) << ReadFile(folder + "/plant.log");
  EXPECT_EQ(controller->Stop(), 0);
  EXPECT_TRUE(FileContains(folder + "/controller_2.log",
                           "no checkpoint " + checkpoint + " yet: starting fresh"))
      << ReadFile(folder + "/controller_2.log");
  ExpectTheUninterruptedRun(folder, checkpoint, cycles);
}

// The same command line with another loop id, or a checkpoint that is not one: the
// controller stops before it joins the domain, with exit 2 (a checkpoint of another loop)
// or 1 (a malformed file, which it leaves as it is), and says why.
TEST(RestartTest, ACheckpointOfAnotherLoopOrAMalformedOneStopsTheController) {
  const std::string folder = TestFolder("restart_misfit");
  const std::string checkpoint = folder + "/checkpoint.txt";
  const int domain = TestDomain();
  process::ChildProcess first(
      LoopCommand(domain, TestLoopId("first"))("neurodmc-controller", {"--checkpoint", checkpoint}),
      folder + "/first.log");
  // Written at start, before the controller joins the domain.
  ASSERT_TRUE(WaitUntil([&] { return std::filesystem::exists(checkpoint); }, 30s))
      << ReadFile(folder + "/first.log");
  EXPECT_EQ(first.Stop(), 0);

  process::ChildProcess other(
      LoopCommand(domain, TestLoopId("other"))("neurodmc-controller", {"--checkpoint", checkpoint}),
      folder + "/other.log");
  EXPECT_EQ(other.Wait(30s).value_or(-1), 2) << ReadFile(folder + "/other.log");
  EXPECT_TRUE(FileContains(
      folder + "/other.log",
      "the checkpoint is of loop '" + TestLoopId("first") + "', not '" + TestLoopId("other") + "'"))
      << ReadFile(folder + "/other.log");

  const std::string garbled = ReadFile(checkpoint).substr(0, 200);
  { std::ofstream(checkpoint, std::ios::trunc) << garbled; }
  process::ChildProcess again(
      LoopCommand(domain, TestLoopId("first"))("neurodmc-controller", {"--checkpoint", checkpoint}),
      folder + "/again.log");
  EXPECT_EQ(again.Wait(30s).value_or(-1), 1) << ReadFile(folder + "/again.log");
  EXPECT_TRUE(FileContains(folder + "/again.log", "weight file '" + checkpoint + "'"))
      << ReadFile(folder + "/again.log");
  EXPECT_EQ(ReadFile(checkpoint), garbled) << "a malformed checkpoint was overwritten";
}

}  // namespace
}  // namespace neurodmc::testing
