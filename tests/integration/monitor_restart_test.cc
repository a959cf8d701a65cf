// A monitor killed with -9 and started again with the same command, at many moments of a
// running loop: every restart records, the rows of the earlier runs stay, and the file stays
// sound. (Seen before: a restart about 3.7 s after the kill recorded nothing in 2 of 5
// tries, and a restart replaced the earlier log.)
#include <gtest/gtest.h>

#include <atomic>
#include <iostream>
#include <random>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "tests/integration/log_database.h"
#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

long MeasurementsOfRun(const std::string& db, int run) {
  return LogDatabase(db).MeasurementsOfRun(run);
}

TEST(MonitorRestartTest, EveryRestartAfterKillMinus9RecordsAndKeepsTheEarlierRows) {
  const std::string folder = TestFolder("monitor_restart");
  const std::string db = folder + "/log.sqlite";
  const int domain = TestDomain();
  const std::string loop = TestLoopId("mrestart");
  const LoopCommand argv(domain, loop);
  // The plant's samples as a reader of the test's own sees them: the clock of the moments.
  dds::Participant observer(domain);
  std::atomic<long> published{0};
  dds::ReaderOptions<neurodmc::Measurement> count;
  count.on_sample = [&](const neurodmc::Measurement& m, const auto&) {
    if (m.loop_id() == loop) ++published;
  };
  dds::TypedReader<neurodmc::Measurement> counter(observer, count);
  // Default transports (shared memory and UDP), where the empty restarts were seen.
  process::ChildProcess controller(argv("neurodmc-controller", {}), folder + "/controller.log");
  // Real time, 5 ms a sample, far longer than the test: it is ended by PID.
  process::ChildProcess plant(
      argv("neurodmc-plant", {"--time-scale", "36000", "--cycles", "100", "--wait-readers", "1"}),
      folder + "/plant.log");
  const std::vector<std::string> monitor_command =
      argv("neurodmc-monitor", {"--db", db, "--view", "none", "--no-plots"});

  // The moments: how many samples a run records before its kill (1 to 300), and for how
  // many of the plant's samples the monitor stays dead (0 to 1000 of 5 ms: either side of
  // the 4 s discovery lease in which the others still believe in the killed one).
  std::mt19937 random(20261218);
  std::uniform_int_distribution<long> samples_before_kill(1, 300);
  std::uniform_int_distribution<long> dead_samples(0, 1000);
  const int restarts = 20;
  std::vector<long> recorded;
  for (int run = 1; run <= restarts + 1; ++run) {
    const std::string log = folder + "/monitor_" + std::to_string(run) + ".log";
    process::ChildProcess monitor(monitor_command, log);
    const long kill_after = samples_before_kill(random);
    const bool recording = WaitUntil([&] { return MeasurementsOfRun(db, run) >= kill_after; }, 30s);
    recorded.push_back(MeasurementsOfRun(db, run));
    ASSERT_TRUE(recording) << "run " << run << " recorded " << recorded.back() << " of "
                           << kill_after << " samples\n"
                           << ReadFile(log) << DescribeStuckProcess(monitor.pid());
    if (run > restarts) {
      EXPECT_EQ(monitor.Stop(), 0) << ReadFile(log);
      break;
    }
    EXPECT_EQ(monitor.Kill(), 128 + 9);
    const long killed_at = published.load();
    const long dead_for = dead_samples(random);
    ASSERT_TRUE(WaitUntil([&] { return published.load() >= killed_at + dead_for; }, 30s))
        << "the plant stopped publishing";
  }

  const LogDatabase log(db);
  ASSERT_TRUE(log.ok());
  EXPECT_EQ(log.Column("PRAGMA integrity_check"), std::vector<std::string>{"ok"});
  EXPECT_EQ(log.Number("SELECT COUNT(*) FROM run"), restarts + 1);
  EXPECT_EQ(log.Number("SELECT COUNT(*) FROM run WHERE finished_at IS NOT NULL"), 1)
      << "only the last run was closed cleanly";
  for (int run = 1; run <= restarts + 1; ++run) {
    EXPECT_GE(MeasurementsOfRun(db, run), recorded[static_cast<std::size_t>(run - 1)])
        << "rows of run " << run << " were lost";
  }
  std::cout << "measurements per run:";
  for (const long n : recorded) std::cout << " " << n;
  std::cout << "\n";
  EXPECT_EQ(plant.Stop(), 0) << ReadFile(folder + "/plant.log");
  EXPECT_EQ(controller.Stop(), 0) << ReadFile(folder + "/controller.log");
}

}  // namespace
}  // namespace neurodmc::testing
