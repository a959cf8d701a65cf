// A monitor that joins a running loop late still gets the current set point and records
// from then on; killed with -9 it leaves a readable log of every sample up to the kill.
#include <gtest/gtest.h>

#include "tests/integration/log_database.h"
#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

TEST(LateJoinerTest, LateMonitorGetsTheSetPointAndSurvivesKillMinus9) {
  const std::string folder = TestFolder("late_joiner");
  const std::string loop = TestLoopId("late");
  const std::string db = folder + "/log.sqlite";
  const LoopCommand argv(TestDomain(), loop);
  process::ChildProcess controller(argv("neurodmc-controller", {}), folder + "/controller.log");
  // Real time, 5 ms a sample; the set point is published once, at sample 0.
  process::ChildProcess plant(
      argv("neurodmc-plant", {"--time-scale", "36000", "--cycles", "10", "--wait-readers", "1"}),
      folder + "/plant.log");
  ASSERT_TRUE(
      WaitUntil([&] { return FileContains(folder + "/plant.log", "sample 300/3000"); }, 60s))
      << ReadFile(folder + "/plant.log");

  process::ChildProcess monitor(
      argv("neurodmc-monitor", {"--db", db, "--udp", "--view", "none", "--no-plots"}),
      folder + "/monitor.log");
  ASSERT_TRUE(WaitUntil(
      [&] {
        const LogDatabase log(db);
        return log.Number("SELECT COUNT(*) FROM measurement") >= 200;
      },
      60s))
      << ReadFile(folder + "/monitor.log");
  EXPECT_EQ(monitor.Kill(), 128 + 9);

  const LogDatabase log(db);
  ASSERT_TRUE(log.ok());
  EXPECT_EQ(log.Column("PRAGMA integrity_check"), std::vector<std::string>{"ok"});
  // The set point went out before the monitor existed; TRANSIENT_LOCAL brought it.
  EXPECT_GE(log.Number("SELECT COUNT(*) FROM set_point WHERE loop_id = '" + loop + "'"), 1);
  const long first = log.Number("SELECT MIN(seq) FROM measurement WHERE loop_id = '" + loop + "'");
  const long last = log.Number("SELECT MAX(seq) FROM measurement WHERE loop_id = '" + loop + "'");
  const long count = log.Number("SELECT COUNT(*) FROM measurement WHERE loop_id = '" + loop + "'");
  EXPECT_GE(first, 300) << "the monitor joined after sample 300";
  EXPECT_GE(count, 200);
  EXPECT_EQ(last - first + 1, count) << "a sample is missing between the join and the kill";

  EXPECT_EQ(plant.Stop(), 0);
  EXPECT_EQ(controller.Stop(), 0);
}

}  // namespace
}  // namespace neurodmc::testing
