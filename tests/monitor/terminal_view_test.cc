#include "tools/monitor/terminal_view.h"

#include <gtest/gtest.h>

#include "idl/learning_warnings.h"
#include "tests/monitor/monitor_test_support.h"

namespace neurodmc::monitor {
namespace {

using testing::MakeControlAction;
using testing::MakeDisturbance;
using testing::MakeMeasurement;
using testing::MakeStatus;
using testing::SmallShape;

MonitorSnapshot TwoCycles() {
  Monitor monitor({"loop-a", false, SmallShape(4)}, nullptr);
  for (std::uint64_t k = 0; k < 9; ++k) {
    monitor.Receive(MakeDisturbance("loop-a", k));
    monitor.Receive(MakeMeasurement("loop-a", k));
    monitor.Receive(MakeControlAction("loop-a", k));
    neurodmc::ControllerStatus s = MakeStatus("loop-a", k);
    s.rejected(3);
    monitor.Receive(s);
  }
  return monitor.Snapshot();
}

ViewContext Context() {
  ViewContext context;
  context.domain = 42;
  context.db = "out/monitor/loop-a.sqlite";
  context.names = {{"x_d", "x_b"}, {"R", "S"}, {"F"}};
  context.time_unit = "min";
  context.target_samples = 20;
  context.elapsed_seconds = 1.25;
  return context;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(TerminalViewTest, ScreenShowsTheLoopItsSignalsAndTheIsePerCycle) {
  const std::string screen = RenderScreen(TwoCycles(), Context());
  for (const char* part :
       {"domain 42", "loop 'loop-a'", "sample 8", "samples 9/20", "rejected 3", "late 0", "x_d",
        "x_b", "U_c", "U_n", "|ΔU_d|", "R ", "S ", "ISE per cycle (2 complete)",
        "cycle 1:", "cycle 2:", "AUTO", "learning on", "out/monitor/loop-a.sqlite"}) {
    EXPECT_TRUE(Contains(screen, part)) << part << "\n" << screen;
  }
  EXPECT_FALSE(Contains(screen, "\x1b"));
  EXPECT_TRUE(Contains(RenderScreen({}, Context()), "waiting for samples"));
}

TEST(TerminalViewTest, ProgressLineIsOnePlainLine) {
  const std::string line = RenderProgressLine(TwoCycles(), Context());
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_FALSE(Contains(line, "\x1b"));
  EXPECT_TRUE(Contains(line, "loop-a: 9/20 (45%) samples, 2 cycles")) << line;
  EXPECT_TRUE(Contains(line, "rejected 3")) << line;
}

// A warning in force shows plainly, naming the MVs at their bound; none shows nothing.
TEST(TerminalViewTest, ShowsTheLearningWarningsInForceAndTheScales) {
  Monitor monitor({"loop-a", false, SmallShape(4)}, nullptr);
  const auto feed = [&](std::uint64_t k, std::uint32_t warnings) {
    monitor.Receive(MakeDisturbance("loop-a", k));
    monitor.Receive(MakeMeasurement("loop-a", k));
    monitor.Receive(MakeControlAction("loop-a", k));
    neurodmc::ControllerStatus s = MakeStatus("loop-a", k);
    s.learning_warnings(warnings);
    s.network_output_at_bound({false, (warnings & dds::kOutputAtBoundWarning) != 0});
    s.network_output_scale({0.5, 0.002});
    s.network_input_scale({0.5});
    monitor.Receive(s);
  };
  feed(0, 0);
  std::string screen = RenderScreen(monitor.Snapshot(), Context());
  EXPECT_FALSE(Contains(screen, "WARN")) << screen;
  EXPECT_TRUE(Contains(screen, "network scales: output [0.5, 0.002] per unit of tanh, input [0.5]"))
      << screen;
  feed(1, dds::kOutputAtBoundWarning | dds::kLearningWorsensWarning);
  screen = RenderScreen(monitor.Snapshot(), Context());
  EXPECT_TRUE(Contains(screen, "WARN output at bound: S (")) << screen;
  EXPECT_TRUE(Contains(screen, "WARN learning worsens")) << screen;
  const std::string line = RenderProgressLine(monitor.Snapshot(), Context());
  EXPECT_TRUE(Contains(line, "WARN output at bound, WARN learning worsens")) << line;
}

TEST(TerminalViewTest, InPlaceRedrawsFromTheTopAndClearsWhatIsLeft) {
  EXPECT_EQ(InPlace("a\nbc\n"), "\x1b[Ha\x1b[K\nbc\x1b[K\n\x1b[J");
  EXPECT_EQ(InPlace("a"), "\x1b[Ha\x1b[K\n\x1b[J");
}

TEST(TerminalViewTest, ProgressIsDueEveryTenthOfTheTargetOrEveryPeriod) {
  ProgressPacer pacer(100, 10.0);
  EXPECT_FALSE(pacer.Due(5, 1.0));
  EXPECT_TRUE(pacer.Due(10, 2.0));
  EXPECT_FALSE(pacer.Due(15, 3.0));
  EXPECT_TRUE(pacer.Due(35, 4.0));  // skipped 20 %: one line
  EXPECT_FALSE(pacer.Due(36, 5.0));
  EXPECT_TRUE(pacer.Due(36, 14.5));  // 10 s since the last line
  ProgressPacer untargeted(0, 10.0);
  EXPECT_FALSE(untargeted.Due(1000, 9.0));
  EXPECT_TRUE(untargeted.Due(1000, 10.0));
  EXPECT_FALSE(untargeted.Due(2000, 15.0));
  EXPECT_TRUE(untargeted.Due(2000, 20.5));
}

}  // namespace
}  // namespace neurodmc::monitor
