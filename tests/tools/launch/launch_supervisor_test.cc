#include "tools/launch/launch_supervisor.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/test_domain.h"

namespace neurodmc::launch {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// Stand-ins for the three processes: shell scripts that meet through files in the run's
// folder, so each case is decided by the order of events, not by how long anything takes.
struct FakeRun {
  explicit FakeRun(const std::string& name) {
    plan.plant_name = "fake";
    plan.loop_id = "north";
    plan.domain = 5;
    plan.cycles = 1;
    plan.cycle_samples = 3;
    plan.samples = 3;
    plan.lockstep = true;
    plan.out = ::testing::TempDir() + neurodmc::testing::TestLoopId("launch-" + name);
    fs::remove_all(plan.out);
    plan.ready_file = plan.out + "/monitor.ready";
    plan.weights = plan.out + "/weights.txt";
    plan.controller_log = plan.out + "/controller.log";
    plan.plant_log = plan.out + "/plant.log";
    plan.discovery_seconds = 60.0;
    plan.run_seconds = 60.0;
    plan.monitor = Script(ReadyThen("exit 0"));
    plan.controller = Script("exec tail -f /dev/null");
    plan.plant = Script(PlantStarts("exit 0"));
  }

  static std::vector<std::string> Script(const std::string& script) {
    return {"/bin/sh", "-c", script};
  }
  // The monitor's part: the ready file, then `rest` once the plant has started.
  std::string ReadyThen(const std::string& rest) const {
    return "touch " + plan.ready_file + "; while [ ! -e " + Started() +
           " ]; do sleep 0.01; done; " + rest;
  }
  std::string PlantStarts(const std::string& rest) const {
    return "echo $$ > " + plan.out + "/plant.pid; touch " + Started() + "; " + rest;
  }
  std::string Started() const { return plan.out + "/plant.started"; }
  // The monitor's export: a summary of one cycle, then `rest`.
  std::string SummaryThen(const std::string& rest) const {
    return "mkdir -p " + plan.out + "/plots; echo '{\"ise_per_cycle\": [[2, 0.5]]}' > " + plan.out +
           "/plots/summary.json; " + rest;
  }

  int Run(LaunchSupervisor::StopWait stop_wait = {}) {
    if (!stop_wait) {
      stop_wait = [](std::chrono::milliseconds pace) {
        std::this_thread::sleep_for(pace);
        return false;
      };
    }
    LaunchSupervisor supervisor(plan, stop_wait, out, err);
    return supervisor.Run();
  }

  LaunchPlan plan;
  std::ostringstream out, err;
};

bool Contains(const std::ostringstream& stream, const std::string& text) {
  return stream.str().find(text) != std::string::npos;
}

TEST(LaunchSupervisorTest, ARunThatEndsWellIsExitZeroAndShowsItsResults) {
  FakeRun run("ok");
  run.plan.monitor = FakeRun::Script(run.ReadyThen(run.SummaryThen("exit 0")));
  EXPECT_EQ(run.Run(), 0) << run.err.str();
  EXPECT_TRUE(Contains(run.out, Headline(run.plan) + "\n")) << run.out.str();
  EXPECT_TRUE(Contains(run.out, ResultsText(run.plan))) << run.out.str();
  // The monitor's own report has the ISE table: not printed a second time.
  EXPECT_FALSE(Contains(run.out, "ISE per cycle")) << run.out.str();
  EXPECT_TRUE(Contains(run.out, "monitor pid ")) << run.out.str();
  EXPECT_TRUE(Contains(run.out, "plant pid ")) << run.out.str();
  EXPECT_FALSE(fs::exists(run.plan.ready_file)) << "the ready file is cleaned up";
  EXPECT_EQ(run.err.str(), "");
}

TEST(LaunchSupervisorTest, AMonitorThatFailsAfterItsSummaryLeavesTheLauncherToShowTheIse) {
  FakeRun run("monitor_fails_late");
  run.plan.monitor = FakeRun::Script(run.ReadyThen(run.SummaryThen("exit 1")));
  EXPECT_EQ(run.Run(), 1) << run.err.str();
  EXPECT_TRUE(Contains(run.out, "ISE per cycle (loop 'north'):\n  cycle 1: 2 0.5   (total 2.5)"))
      << run.out.str();
}

TEST(LaunchSupervisorTest, APlantThatFailsGivesItsExitCode) {
  FakeRun run("plant_fails");
  run.plan.plant = FakeRun::Script(run.PlantStarts("exit 4"));
  EXPECT_EQ(run.Run(), 4);
  EXPECT_TRUE(
      Contains(run.err, "the plant failed with exit code 4 (see " + run.plan.out + "/plant.log)"))
      << run.err.str();
}

TEST(LaunchSupervisorTest, AControllerThatEndsEarlyIsExitOneAndEndsThePlant) {
  FakeRun run("controller_ends");
  run.plan.controller =
      FakeRun::Script("while [ ! -e " + run.Started() + " ]; do sleep 0.01; done; exit 1");
  run.plan.plant = FakeRun::Script(run.PlantStarts("exec tail -f /dev/null"));
  EXPECT_EQ(run.Run(), 1);
  EXPECT_TRUE(Contains(run.err, "a process ended early (see " + run.plan.out + "/*.log)"))
      << run.err.str();
  // The plant was ended by PID (and reaped): no such process any more.
  std::ifstream pid_file(run.plan.out + "/plant.pid");
  pid_t pid = 0;
  ASSERT_TRUE(pid_file >> pid);
  EXPECT_EQ(kill(pid, 0), -1);
  EXPECT_EQ(errno, ESRCH);
}

TEST(LaunchSupervisorTest, AMonitorThatFailsIsExitOne) {
  FakeRun run("monitor_fails");
  run.plan.monitor = FakeRun::Script(run.ReadyThen("exit 5"));
  run.plan.plant = FakeRun::Script(run.PlantStarts("exec tail -f /dev/null"));
  EXPECT_EQ(run.Run(), 1);
  EXPECT_TRUE(Contains(run.err, "a process ended early")) << run.err.str();
}

TEST(LaunchSupervisorTest, NoPlantStartsUntilTheMonitorHearsTheController) {
  FakeRun run("no_ready");
  // A ready file left by an earlier run is not taken for this monitor's word.
  fs::create_directories(run.plan.out);
  std::ofstream(run.plan.ready_file) << "ready\n";
  run.plan.monitor = FakeRun::Script("exec tail -f /dev/null");
  run.plan.discovery_seconds = 0.2;
  EXPECT_EQ(run.Run(), 3);
  EXPECT_TRUE(Contains(run.err, "the monitor and the controller did not find each other (see " +
                                    run.plan.out + "/controller.log)"))
      << run.err.str();
  EXPECT_FALSE(fs::exists(run.Started()));
}

TEST(LaunchSupervisorTest, AControllerThatDiesBeforeDiscoveryEndsTheWaitAtOnce) {
  FakeRun run("controller_dies");
  run.plan.monitor = FakeRun::Script("exec tail -f /dev/null");
  run.plan.controller = FakeRun::Script("exit 2");
  EXPECT_EQ(run.Run(), 3);  // long before the 60 s of discovery
  EXPECT_TRUE(Contains(run.err, "did not find each other")) << run.err.str();
  EXPECT_FALSE(fs::exists(run.Started()));
}

TEST(LaunchSupervisorTest, ARunLongerThanItsBoundIsExitThree) {
  FakeRun run("too_long");
  run.plan.plant = FakeRun::Script(run.PlantStarts("exec tail -f /dev/null"));
  run.plan.run_seconds = 0.3;
  EXPECT_EQ(run.Run(), 3);
  EXPECT_TRUE(Contains(run.err, "the run did not finish within 0.3 s")) << run.err.str();
}

TEST(LaunchSupervisorTest, AStopRequestEndsEveryProcessWithExit130) {
  FakeRun run("interrupted");
  run.plan.plant = FakeRun::Script(run.PlantStarts("exec tail -f /dev/null"));
  const std::string started = run.Started();
  EXPECT_EQ(run.Run([&](std::chrono::milliseconds pace) {
    std::this_thread::sleep_for(pace);
    return fs::exists(started);  // Ctrl-C once the plant runs
  }),
            130);
  EXPECT_TRUE(Contains(run.out, "\ninterrupted: stopping every process\n")) << run.out.str();
  EXPECT_TRUE(Contains(run.out, ResultsText(run.plan))) << run.out.str();
}

}  // namespace
}  // namespace neurodmc::launch
