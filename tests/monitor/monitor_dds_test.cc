// The monitor's recorder and join wired to DDS readers, fed by a test publisher in the same
// process over a domain of the test's own.
#include <gtest/gtest.h>

#include "idl/participant.h"
#include "idl/typed_writer.h"
#include "idl/wire_vector.h"
#include "tests/monitor/monitor_test_support.h"
#include "tests/support/test_domain.h"
#include "tools/metrics/cycle_accumulator.h"
#include "tools/monitor/log_reader.h"
#include "tools/monitor/monitor_subscriber.h"
#include "tools/monitor/sqlite_db.h"

namespace neurodmc::monitor {
namespace {

using namespace std::chrono_literals;
using neurodmc::testing::TestDomain;
using neurodmc::testing::TestLoopId;
using testing::MakeControlAction;
using testing::MakeDisturbance;
using testing::MakeMeasurement;
using testing::MakeSetPoint;
using testing::MakeStatus;
using testing::SmallMeta;
using testing::SmallShape;
using testing::TestFolder;
using testing::WaitUntil;

std::int64_t Rows(const std::string& path, const std::string& table) {
  SqliteDb db(path, SqliteDb::Mode::kReadOnly);
  return std::stoll(db.QueryText("SELECT COUNT(*) FROM " + table));
}

// The writers of a plant and a controller, in the test process.
struct TestPublisher {
  explicit TestPublisher(int domain)
      : participant(domain),
        measurement(participant),
        disturbance(participant),
        set_point(participant),
        control(participant),
        status(participant) {}
  bool WaitForMonitor(std::chrono::seconds timeout) {
    return measurement.WaitForMatch(timeout) && disturbance.WaitForMatch(timeout) &&
           set_point.WaitForMatch(timeout) && control.WaitForMatch(timeout) &&
           status.WaitForMatch(timeout);
  }
  dds::Participant participant;
  dds::TypedWriter<neurodmc::Measurement> measurement;
  dds::TypedWriter<neurodmc::Disturbance> disturbance;
  dds::TypedWriter<neurodmc::SetPoint> set_point;
  dds::TypedWriter<neurodmc::ControlAction> control;
  dds::TypedWriter<neurodmc::ControllerStatus> status;
};

TEST(MonitorDdsTest, RecordsEverySampleOfItsLoopAndSumsTheIsePerCycle) {
  const std::string loop = TestLoopId("dds");
  const std::string path = TestFolder("dds") + "/log.sqlite";
  const int n = 4, samples = 40;
  SampleLog log(path, SmallMeta(loop));
  Monitor monitor({loop, false, SmallShape(n)}, &log);
  dds::Participant monitor_participant(TestDomain());
  MonitorSubscriber subscriber(monitor_participant, monitor);
  TestPublisher publisher(TestDomain());
  ASSERT_TRUE(publisher.WaitForMonitor(10s));
  ASSERT_TRUE(subscriber.WaitForWriters(10s, true, true, true, true, true));

  ASSERT_TRUE(publisher.set_point.Write(MakeSetPoint(loop, 0.0, 0.5, 0.25)));
  for (std::uint64_t k = 0; k < samples; ++k) {
    ASSERT_TRUE(publisher.disturbance.Write(MakeDisturbance(loop, k)));
    ASSERT_TRUE(publisher.measurement.Write(MakeMeasurement(loop, k)));
    ASSERT_TRUE(publisher.measurement.Write(MakeMeasurement("another-loop", k)));
    ASSERT_TRUE(publisher.control.Write(MakeControlAction(loop, k)));
    ASSERT_TRUE(publisher.status.Write(MakeStatus(loop, k)));
  }
  // Every row committed and readable by another connection, within a bound.
  ASSERT_TRUE(WaitUntil(
      [&] {
        return Rows(path, "measurement") == samples && Rows(path, "controller_status") == samples &&
               Rows(path, "control_action") == samples && Rows(path, "disturbance") == samples &&
               Rows(path, "set_point") == 1 && Rows(path, "cycle_ise") == samples / n;
      },
      20000ms))
      << Rows(path, "measurement") << " measurements, " << Rows(path, "cycle_ise") << " cycles";
  EXPECT_EQ(monitor.samples(), static_cast<std::uint64_t>(samples));

  // The ISE per cycle is CycleAccumulator's over the same samples, bit for bit.
  const auto cycles = monitor.Cycles(loop);
  ASSERT_EQ(cycles.size(), static_cast<std::size_t>(samples / n));
  metrics::CycleAccumulator reference(2, 2, SmallShape().sample_time);
  for (int c = 0; c < samples / n; ++c) {
    reference.Reset();
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::uint64_t>(c * n + i);
      const neurodmc::ControllerStatus s = MakeStatus(loop, k);
      reference.Add(dds::FromWire(MakeMeasurement(loop, k).values()), dds::FromWire(s.setpoint()),
                    dds::FromWire(s.delta_u_disturbance()));
    }
    const metrics::CycleStats expected = reference.Stats();
    EXPECT_EQ(cycles[static_cast<std::size_t>(c)].cycle, static_cast<std::uint64_t>(c + 1));
    EXPECT_EQ(cycles[static_cast<std::size_t>(c)].stats.ise(0), expected.ise(0)) << c;
    EXPECT_EQ(cycles[static_cast<std::size_t>(c)].stats.ise(1), expected.ise(1)) << c;
  }
  // What the log holds came off the wire unchanged.
  const SampleLogContents contents = ReadSampleLog(path);
  std::uint64_t k = 0;
  for (const LogRecord& r : contents.records) {
    if (const auto* m = std::get_if<neurodmc::Measurement>(&r.item)) {
      EXPECT_TRUE(*m == MakeMeasurement(loop, k)) << k;
      ++k;
    }
  }
  EXPECT_EQ(k, static_cast<std::uint64_t>(samples));
}

// The monitor's readers request no deadline (the contract, idl/README.md), so a plant whose
// writers offer a long one, or none, is still heard. (They asked for 24 h until 2026-12:
// a writer offering 48 h was refused, and every sample rescheduled a timer.)
TEST(MonitorDdsTest, WritersOfferingAnyDeadlineAreHeard) {
  const std::string loop = TestLoopId("any_deadline");
  const std::string path = TestFolder("any_deadline") + "/log.sqlite";
  SampleLog log(path, SmallMeta(loop));
  Monitor monitor({loop, false, SmallShape(4)}, &log);
  dds::Participant monitor_participant(TestDomain());
  MonitorSubscriber subscriber(monitor_participant, monitor);
  dds::Participant plant(TestDomain());
  dds::WriterOptions two_days;
  two_days.deadline = std::chrono::hours(48);
  dds::TypedWriter<neurodmc::Measurement> measurement(plant, two_days);
  ASSERT_TRUE(measurement.WaitForMatch(10s));
  ASSERT_TRUE(measurement.Write(MakeMeasurement(loop, 0)));
  ASSERT_TRUE(WaitUntil([&] { return Rows(path, "measurement") == 1; }, 20000ms));
}

TEST(MonitorDdsTest, ALateMonitorStillGetsTheCurrentSetPoint) {
  const std::string loop = TestLoopId("late");
  const std::string path = TestFolder("late") + "/log.sqlite";
  TestPublisher publisher(TestDomain());
  ASSERT_TRUE(publisher.set_point.Write(MakeSetPoint(loop, 0.0, 1.0, 2.0)));
  ASSERT_TRUE(publisher.set_point.Write(MakeSetPoint(loop, 30.0, 0.125, -0.5)));  // current

  SampleLog log(path, SmallMeta(loop));
  Monitor monitor({loop, false, SmallShape(4)}, &log);
  dds::Participant monitor_participant(TestDomain());
  MonitorSubscriber subscriber(monitor_participant, monitor);
  ASSERT_TRUE(WaitUntil([&] { return Rows(path, "set_point") == 1; }, 20000ms));
  SqliteDb db(path, SqliteDb::Mode::kReadOnly);
  EXPECT_EQ(db.QueryText("SELECT r FROM set_point"), "[0.125,-0.5]");
  EXPECT_EQ(db.QueryText("SELECT t FROM set_point"), "30.0");
}

}  // namespace
}  // namespace neurodmc::monitor
