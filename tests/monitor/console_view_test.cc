#include "tools/monitor/console_view.h"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

#include "tests/monitor/monitor_test_support.h"

namespace neurodmc::monitor {
namespace {

using testing::Feed;
using testing::SmallShape;

ViewContext Context(std::uint64_t target_samples) {
  ViewContext context;
  context.domain = 9;
  context.db = "log.sqlite";
  context.names = {{"x_d", "x_b"}, {"R", "S"}, {"F"}};
  context.time_unit = "min";
  context.target_samples = target_samples;
  return context;
}

TEST(ConsoleViewTest, AutoIsLiveOnATerminalAndPlainElsewhere) {
  EXPECT_EQ(ChooseViewMode("auto", true), ViewMode::kLive);
  EXPECT_EQ(ChooseViewMode("auto", false), ViewMode::kPlain);
  for (const bool terminal : {false, true}) {
    EXPECT_EQ(ChooseViewMode("live", terminal), ViewMode::kLive);
    EXPECT_EQ(ChooseViewMode("plain", terminal), ViewMode::kPlain);
    EXPECT_EQ(ChooseViewMode("none", terminal), ViewMode::kNone);
  }
  EXPECT_THROW(ChooseViewMode("fancy", true), std::invalid_argument);
}

TEST(ConsoleViewTest, LiveClearsTheScreenOnceThenRedrawsTheScreenInPlace) {
  Monitor hub({"a", false, SmallShape()}, nullptr);
  for (std::uint64_t k = 0; k < 3; ++k) Feed(hub, k);
  std::ostringstream out;
  ConsoleView view(ViewMode::kLive, Context(10), out);
  view.Begin();
  EXPECT_EQ(out.str(), "\x1b[2J");
  out.str("");
  view.Render(hub, 1.5, false);
  ViewContext at = Context(10);
  at.elapsed_seconds = 1.5;
  EXPECT_EQ(out.str(), InPlace(RenderScreen(hub.Snapshot(), at)));
}

TEST(ConsoleViewTest, PlainPrintsAProgressLineWhenDueOrForced) {
  Monitor hub({"a", false, SmallShape()}, nullptr);
  std::ostringstream out;
  ConsoleView view(ViewMode::kPlain, Context(10), out);
  view.Begin();
  view.Render(hub, 0.5, false);
  EXPECT_EQ(out.str(), "");  // nothing new yet
  Feed(hub, 0);              // 10 % of the target
  view.Render(hub, 0.7, false);
  ViewContext at = Context(10);
  at.elapsed_seconds = 0.7;
  const std::string first = RenderProgressLine(hub.Snapshot(), at) + "\n";
  EXPECT_EQ(out.str(), first);
  view.Render(hub, 0.8, false);
  EXPECT_EQ(out.str(), first);  // the same decile: not again
  view.Render(hub, 0.9, true);
  at.elapsed_seconds = 0.9;
  EXPECT_EQ(out.str(), first + RenderProgressLine(hub.Snapshot(), at) + "\n");
}

TEST(ConsoleViewTest, NoneShowsNothing) {
  Monitor hub({"a", false, SmallShape()}, nullptr);
  Feed(hub, 0);
  std::ostringstream out;
  ConsoleView view(ViewMode::kNone, Context(1), out);
  view.Begin();
  view.Render(hub, 100.0, false);
  view.Render(hub, 200.0, true);
  EXPECT_EQ(out.str(), "");
}

}  // namespace
}  // namespace neurodmc::monitor
