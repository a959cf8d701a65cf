#include "tools/monitor/monitor_loop.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/monitor/monitor_test_support.h"

namespace neurodmc::monitor {
namespace {

using testing::Feed;
using testing::SmallShape;
using testing::TestFolder;
using Outcome = MonitorLoop::Outcome;

ViewContext Context() {
  ViewContext context;
  context.names = {{"x_d", "x_b"}, {"R", "S"}, {"F"}};
  context.target_samples = 4;
  return context;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The loop in the test's thread: the ports decide when anything happens, so nothing waits.
struct LoopRun {
  Monitor hub{{"a", false, SmallShape()}, nullptr};
  std::ostringstream out;
  ConsoleView view{ViewMode::kPlain, Context(), out};
  int waits = 0;
  int peer_checks = 0;
  std::string write_error;

  MonitorLoop::Ports Ports(int stop_after_waits, int peers_ready_after = 0) {
    return {
        [this, stop_after_waits](std::chrono::milliseconds) { return ++waits > stop_after_waits; },
        [this, peers_ready_after] { return ++peer_checks > peers_ready_after; },
        [this] { return write_error; }};
  }
};

TEST(MonitorLoopTest, TheStopRuleEndsTheRunWithAFinalProgressLine) {
  LoopRun run;
  for (std::uint64_t k = 0; k < 4; ++k) Feed(run.hub, k);
  MonitorLoop loop(run.hub, run.view, StopRule({4, 0.0, 5.0}), "");
  EXPECT_EQ(loop.Run(run.Ports(1000)), Outcome::kStopRule);
  EXPECT_EQ(run.waits, 1);
  EXPECT_EQ(run.peer_checks, 0);  // no ready file asked for
  EXPECT_NE(run.out.str().find("a: 4/4 (100%) samples"), std::string::npos) << run.out.str();
}

TEST(MonitorLoopTest, AStopRequestEndsTheRun) {
  LoopRun run;
  MonitorLoop loop(run.hub, run.view, StopRule({}), "");
  EXPECT_EQ(loop.Run(run.Ports(3)), Outcome::kStopRequest);
  EXPECT_EQ(run.waits, 4);
  EXPECT_FALSE(run.out.str().empty());  // the last line is forced
}

TEST(MonitorLoopTest, WritesTheReadyFileOnceThePeersAreHeardAndAsksNoMore) {
  LoopRun run;
  const std::string ready = TestFolder("loop_ready") + "/monitor.ready";
  MonitorLoop loop(run.hub, run.view, StopRule({}), ready);
  EXPECT_EQ(loop.Run(run.Ports(2, 5)), Outcome::kStopRequest);
  EXPECT_FALSE(std::filesystem::exists(ready));  // the peers were not heard in two rounds
  LoopRun heard;
  MonitorLoop again(heard.hub, heard.view, StopRule({}), ready);
  EXPECT_EQ(again.Run(heard.Ports(5, 2)), Outcome::kStopRequest);
  EXPECT_EQ(ReadFile(ready), "ready\n");
  EXPECT_EQ(heard.peer_checks, 3);
}

TEST(MonitorLoopTest, AWriteErrorOfTheLogEndsTheRun) {
  LoopRun run;
  run.write_error = "disk full";
  MonitorLoop loop(run.hub, run.view, StopRule({}), "");
  EXPECT_EQ(loop.Run(run.Ports(1000)), Outcome::kWriteFailed);
  EXPECT_EQ(run.waits, 1);
}

}  // namespace
}  // namespace neurodmc::monitor
