// The three processes in closed loop over DDS, started by neurodmc-launch.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstring>
#include <iostream>
#include <thread>

#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

struct LaunchResult {
  int exit_code = -1;
  std::string folder;
  nlohmann::json summary;  // the monitor's
};

process::ChildProcess StartLaunch(const std::string& folder, int domain, const std::string& loop,
                                  const std::vector<std::string>& extra) {
  std::vector<std::string> argv{Binary("neurodmc-launch"),
                                WoodBerryScenario(),
                                "--domain",
                                std::to_string(domain),
                                "--loop-id",
                                loop,
                                "--out",
                                folder};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return process::ChildProcess(argv, folder + ".launch.log");
}

LaunchResult Finish(process::ChildProcess& launch, const std::string& folder,
                    std::chrono::seconds timeout) {
  LaunchResult result;
  result.folder = folder;
  const auto code = launch.Wait(timeout);
  result.exit_code = code ? *code : launch.Stop();
  result.summary = ReadJson(folder + "/plots/summary.json");
  return result;
}

std::string Logs(const std::string& folder) {
  return ReadFile(folder + ".launch.log") + ReadFile(folder + "/plant.log") +
         ReadFile(folder + "/controller.log");
}

TEST(ClosedLoopTest, LockstepOverDdsEqualsInProcessToRoundOff) {
  const int cycles = 4;
  const std::string folder = TestFolder("lockstep");
  process::ChildProcess launch = StartLaunch(folder, TestDomain(), TestLoopId("lockstep"),
                                             {"--lockstep", "--cycles", std::to_string(cycles)});
  const LaunchResult dds = Finish(launch, folder, 120s);
  ASSERT_EQ(dds.exit_code, 0) << Logs(folder);
  const nlohmann::json reference = InProcessTraining(folder + "/in_process", cycles);

  ASSERT_EQ(dds.summary["ise_per_cycle"].size(), static_cast<std::size_t>(cycles)) << dds.summary;
  const std::vector<double> over_dds = IsePerCycle(dds.summary);
  const std::vector<double> in_process = IsePerCycle(reference);
  ASSERT_EQ(over_dds.size(), in_process.size());
  const double ise_difference = MaxRelativeDifference(over_dds, in_process);
  EXPECT_LE(ise_difference, kWireRoundOff) << dds.summary << "\n" << reference;
  const std::vector<double> weights = NumbersAfterHeader(folder + "/weights.txt");
  ASSERT_FALSE(weights.empty());
  const double weight_difference = MaxRelativeDifference(
      weights, NumbersAfterHeader(folder + "/in_process/wb_train/final_weights.txt"));
  EXPECT_LE(weight_difference, kWireRoundOff);
  std::cout << "relative difference to the in-process run: ISE " << ise_difference << ", weights "
            << weight_difference << "\n";
  EXPECT_EQ(dds.summary["rejected"].get<long>(), 0);
}

TEST(ClosedLoopTest, RealTimeRunLearnsWithNoRejectedSample) {
  const std::string folder = TestFolder("real_time");
  // 3-min samples at ×18000: 10 ms each, 4 cycles of 300 samples in about 12 s.
  process::ChildProcess launch = StartLaunch(folder, TestDomain(), TestLoopId("rt"),
                                             {"--time-scale", "18000", "--cycles", "4"});
  const LaunchResult run = Finish(launch, folder, 120s);
  ASSERT_EQ(run.exit_code, 0) << Logs(folder);
  const auto& ise = run.summary["ise_per_cycle"];
  ASSERT_EQ(ise.size(), 4u) << run.summary;
  // Wall-clock timing on a shared machine can disturb one cycle; learning shows in the
  // better of the last two against the untrained first.
  EXPECT_LT(std::min(CycleTotal(ise[2]), CycleTotal(ise[3])), 0.5 * CycleTotal(ise[0]))
      << run.summary;
  EXPECT_EQ(run.summary["rejected"].get<long>(), 0);
}

TEST(ClosedLoopTest, ParallelLaunchesOnTwoDomainsDoNotCrossTalk) {
  const std::string a = TestFolder("parallel_a"), b = TestFolder("parallel_b");
  // The same loop id on both: only the domain keeps them apart.
  const std::string loop = TestLoopId("parallel");
  process::ChildProcess first =
      StartLaunch(a, TestDomain(0), loop, {"--lockstep", "--cycles", "3"});
  process::ChildProcess second =
      StartLaunch(b, TestDomain(50), loop, {"--lockstep", "--cycles", "3"});
  const LaunchResult ra = Finish(first, a, 120s);
  const LaunchResult rb = Finish(second, b, 120s);
  ASSERT_EQ(ra.exit_code, 0) << Logs(a);
  ASSERT_EQ(rb.exit_code, 0) << Logs(b);
  const nlohmann::json reference = InProcessTraining(a + "/in_process", 3);
  // Cross-talk would show as rejected duplicates or as other numbers.
  EXPECT_LE(MaxRelativeDifference(IsePerCycle(ra.summary), IsePerCycle(reference)), kWireRoundOff);
  EXPECT_LE(MaxRelativeDifference(IsePerCycle(rb.summary), IsePerCycle(reference)), kWireRoundOff);
  EXPECT_EQ(ra.summary["rejected"].get<long>(), 0);
  EXPECT_EQ(rb.summary["rejected"].get<long>(), 0);
  EXPECT_EQ(ra.summary["samples"].get<long>(), 900);
  EXPECT_EQ(rb.summary["samples"].get<long>(), 900);
}

// The PIDs the launcher says it started ("monitor pid N, controller pid N", "plant pid N").
std::vector<pid_t> ChildPids(const std::string& launch_log) {
  std::vector<pid_t> pids;
  const std::string text = ReadFile(launch_log);
  for (std::size_t at = text.find(" pid "); at != std::string::npos;
       at = text.find(" pid ", at + 1)) {
    pids.push_back(static_cast<pid_t>(std::stol(text.substr(at + 5))));
  }
  return pids;
}

// SIGKILL cannot be caught: the children end by their parent-death signal. SIGHUP (the
// terminal closed) is a stop request, like Ctrl-C.
class LauncherEndsTest : public ::testing::TestWithParam<int> {};

TEST_P(LauncherEndsTest, NoChildOutlivesTheLauncher) {
  const int signal_number = GetParam();
  const std::string folder = TestFolder("launcher_signal_" + std::to_string(signal_number));
  process::ChildProcess launch =
      StartLaunch(folder, TestDomain(signal_number), TestLoopId("sig"), {"--lockstep"});
  // Every child has started once the plant has: the launcher starts it last.
  ASSERT_TRUE(WaitUntil([&] { return ChildPids(folder + ".launch.log").size() == 3; }, 60s))
      << Logs(folder);
  const std::vector<pid_t> children = ChildPids(folder + ".launch.log");
  ASSERT_EQ(kill(launch.pid(), signal_number), 0);
  const int code = launch.Wait(30s).value_or(-1);
  EXPECT_EQ(code, signal_number == SIGKILL ? 128 + SIGKILL : 130) << Logs(folder);
  for (const pid_t child : children) {
    EXPECT_TRUE(WaitUntil([&] { return ProcessGone(child); }, 20s))
        << "child " << child << " survived the launcher\n"
        << DescribeStuckProcess(child);
    if (!ProcessGone(child)) kill(child, SIGKILL);  // this test's to end, whatever happened
  }
}

INSTANTIATE_TEST_SUITE_P(Signals, LauncherEndsTest, ::testing::Values(SIGKILL, SIGHUP),
                         [](const auto& signal_case) {
                           return std::string(strsignal(signal_case.param));
                         });

}  // namespace
}  // namespace neurodmc::testing

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

// A plant that keeps the previous control on 10 % of the samples (seeded, in lockstep: the
// same samples every run). With applied-MV readback the DMC's record and the learning signal
// stay right and learning ends within 1.7 × the clean run's final-cycle ISE (10 % of the
// samples are not learned from, and the filtered update's passes around a held sample
// hold a U_n that was not applied: 1.53 × measured); without it
// (the plant sends no readback) the DMC predicts from moves that were not made, and it ends
// worse.
TEST(ClosedLoopTest, ReadbackKeepsLearningRightWhenThePlantHoldsControls) {
  const int cycles = 6;
  auto run = [&](const std::string& name, const std::vector<std::string>& extra) {
    const std::string folder = TestFolder(name);
    std::vector<std::string> options{"--lockstep", "--cycles", std::to_string(cycles)};
    options.insert(options.end(), extra.begin(), extra.end());
    process::ChildProcess launch = StartLaunch(folder, TestDomain(), TestLoopId(name), options);
    const LaunchResult result = Finish(launch, folder, 180s);
    EXPECT_EQ(result.exit_code, 0) << Logs(folder);
    return result.summary;
  };
  const nlohmann::json clean = run("clean", {});
  const nlohmann::json held = run("held", {"--hold-controls", "0.1"});
  const nlohmann::json blind = run("held_blind", {"--hold-controls", "0.1", "--no-readback"});
  const double clean_last = CycleTotals(clean).back();
  const double held_last = CycleTotals(held).back();
  const double blind_last = CycleTotals(blind).back();
  std::cout << "final-cycle ISE: clean " << clean_last << ", 10 % held with readback " << held_last
            << ", without " << blind_last << "\n";
  EXPECT_GT(held["held"].get<long>(), 0) << "the controller saw no held control";
  EXPECT_EQ(blind["held"].get<long>(), 0) << "no readback: nothing to see";
  EXPECT_LE(held_last, 1.7 * clean_last);
  EXPECT_GT(blind_last, held_last);
}

}  // namespace
}  // namespace neurodmc::testing
