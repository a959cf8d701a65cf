#include "tools/monitor/monitor.h"

#include <gtest/gtest.h>

#include <thread>

#include "tests/monitor/monitor_test_support.h"
#include "tests/support/log_capture.h"
#include "tools/monitor/log_reader.h"

namespace neurodmc::monitor {
namespace {

using namespace std::chrono_literals;
using testing::Feed;
using testing::MakeControlAction;
using testing::MakeDisturbance;
using testing::MakeMeasurement;
using testing::MakeSetPoint;
using testing::MakeStatus;
using testing::SmallMeta;
using testing::SmallShape;
using testing::TestFolder;

TEST(MonitorTest, TakesOnlyItsLoopAndLogsEverySampleAndEveryCycle) {
  const std::string path = TestFolder("hub") + "/log.sqlite";
  {
    SampleLog log(path, SmallMeta("mine"));
    Monitor monitor({"mine", false, SmallShape(4)}, &log);
    monitor.Receive(MakeSetPoint("mine", 0.0, 1.0, 2.0));
    monitor.Receive(MakeSetPoint("other", 0.0, 1.0, 2.0));
    for (std::uint64_t k = 0; k < 10; ++k) {
      Feed(monitor, k, "mine");
      Feed(monitor, k, "other");
    }
    monitor.Finish();
    EXPECT_EQ(monitor.samples(), 10u);
    EXPECT_EQ(monitor.LastMeasurements(), (std::map<std::string, std::uint64_t>{{"mine", 9}}));
    EXPECT_TRUE(monitor.JoinedThrough(monitor.LastMeasurements()));
    ASSERT_EQ(monitor.Cycles("mine").size(), 2u);
    EXPECT_TRUE(monitor.Cycles("other").empty());
    const MonitorSnapshot snapshot = monitor.Snapshot(1);
    ASSERT_EQ(snapshot.loops.size(), 1u);
    EXPECT_EQ(snapshot.loops[0].loop_id, "mine");
    EXPECT_EQ(snapshot.loops[0].cycles, 2u);
    ASSERT_EQ(snapshot.loops[0].recent_cycles.size(), 1u);
    EXPECT_EQ(snapshot.loops[0].recent_cycles[0].cycle, 2u);
    EXPECT_EQ(snapshot.logged, 1u + 40u + 2u);  // set point, 4 topics × 10, 2 cycles
  }
  const SampleLogContents contents = ReadSampleLog(path);
  EXPECT_EQ(contents.records.size(), 43u);
  EXPECT_EQ(contents.LoopIds(), std::vector<std::string>{"mine"});
  std::vector<CycleRecord> cycles;
  for (const LogRecord& r : contents.records) {
    if (const auto* c = std::get_if<CycleRecord>(&r.item)) cycles.push_back(*c);
  }
  ASSERT_EQ(cycles.size(), 2u);
  EXPECT_EQ(cycles[1].cycle, 2u);
  EXPECT_EQ(cycles[1].first_sequence, 4u);
  EXPECT_EQ(cycles[1].samples, 4);
}

// A hot standby that took over publishes a greater drive term: a takeover, not a second
// controller; the old primary's later statuses (a smaller term) do not count as driving.
TEST(MonitorTest, TellsATakeoverByAHotStandbyFromASecondController) {
  Monitor monitor({"mine", false, SmallShape(4)}, nullptr);
  monitor.Receive(testing::MakeMeasurement("mine", 0));
  neurodmc::testing::LogCapture log;
  monitor.NoteController("mine", "writer-a", 0, 0);
  monitor.NoteController("mine", "writer-s", 1, 42);
  EXPECT_EQ(monitor.Snapshot().loops.at(0).controllers, 1u);
  EXPECT_TRUE(
      log.Contains("loop 'mine': controller writer-s took over at sample 42 (drive term 1)"))
      << log.text();
  monitor.NoteController("mine", "writer-a", 0, 0);  // the old primary, before it stands down
  EXPECT_EQ(monitor.Snapshot().loops.at(0).controllers, 1u);
  EXPECT_FALSE(log.Contains("second controller")) << log.text();
  monitor.NoteController("mine", "writer-x", 1, 0);  // a second one at the driving term
  EXPECT_EQ(monitor.Snapshot().loops.at(0).controllers, 2u);
  EXPECT_TRUE(log.Contains("a second controller publishes on it")) << log.text();
}

TEST(MonitorTest, SaysWhenASecondControllerPublishesOnItsLoopAndWhenTheRunEnds) {
  Monitor monitor({"mine", false, SmallShape(4)}, nullptr);
  monitor.Receive(testing::MakeMeasurement("mine", 0));
  EXPECT_FALSE(monitor.AllRunsEnded());
  neurodmc::testing::LogCapture log;
  monitor.NoteController("mine", "writer-a");
  monitor.NoteController("mine", "writer-a");
  monitor.NoteController("other", "writer-b");  // not its loop
  EXPECT_EQ(monitor.Snapshot().loops.at(0).controllers, 1u);
  EXPECT_FALSE(log.Contains("second controller"));
  monitor.NoteController("mine", "writer-c");
  monitor.NoteController("mine", "writer-d");
  EXPECT_EQ(monitor.Snapshot().loops.at(0).controllers, 3u);
  EXPECT_TRUE(
      log.Contains("loop 'mine': a second controller publishes on it (writers writer-a "
                   "and writer-c)"))
      << log.text();
  monitor.RunEnded("other");
  EXPECT_FALSE(monitor.AllRunsEnded());
  monitor.RunEnded("mine");
  EXPECT_TRUE(monitor.AllRunsEnded());
  EXPECT_TRUE(monitor.Snapshot().loops.at(0).run_ended);
  monitor.Receive(testing::MakeMeasurement("mine", 1));  // a new run
  EXPECT_FALSE(monitor.AllRunsEnded());
}

TEST(MonitorTest, AllLoopsKeepsEachLoopApartUnderConcurrentCallers) {
  Monitor monitor({"", true, SmallShape(4)}, nullptr);
  std::vector<std::thread> threads;
  for (const std::string loop : {"a", "b", "c"}) {
    // Each topic from its own thread, like the DDS listener threads.
    threads.emplace_back([&monitor, loop] {
      for (std::uint64_t k = 0; k < 40; ++k) monitor.Receive(MakeMeasurement(loop, k));
    });
    threads.emplace_back([&monitor, loop] {
      for (std::uint64_t k = 0; k < 40; ++k) monitor.Receive(MakeStatus(loop, k));
    });
    threads.emplace_back([&monitor, loop] {
      for (std::uint64_t k = 0; k < 40; ++k) {
        monitor.Receive(MakeControlAction(loop, k));
        monitor.Receive(MakeDisturbance(loop, k));
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(monitor.samples(), 120u);
  EXPECT_TRUE(monitor.JoinedThrough(monitor.LastMeasurements()));
  for (const std::string loop : {"a", "b", "c"}) {
    const auto cycles = monitor.Cycles(loop);
    ASSERT_EQ(cycles.size(), 10u) << loop;
    EXPECT_EQ(cycles[3].stats.ise, monitor.Cycles("a")[3].stats.ise);  // same samples
  }
}

}  // namespace
}  // namespace neurodmc::monitor
