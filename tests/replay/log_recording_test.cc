// Reading a neurodmc-monitor sample log into the samples to replay: one per sequence number
// (repeats dropped), the set points placed on the sample they start at, the recorded u, and
// clear errors for what cannot be replayed.
#include "tools/replay/log_recording.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/monitor/monitor_test_support.h"
#include "tools/monitor/sample_log.h"
#include "tools/monitor/sqlite_db.h"
#include "tools/replay/read_recording.h"

namespace neurodmc::replay {
namespace {

using monitor::SampleLog;
using monitor::testing::MakeControlAction;
using monitor::testing::MakeDisturbance;
using monitor::testing::MakeMeasurement;
using monitor::testing::MakeSetPoint;
using monitor::testing::MakeStatus;
using monitor::testing::SmallMeta;
using monitor::testing::TestFolder;

// Appends items one by one; rx follows the order given.
template <class... Items>
void Record(SampleLog& log, Items&&... items) {
  (log.Append(monitor::LogItem{std::forward<Items>(items)}), ...);
}

// A lockstep-like log of loop "a" with samples 0..n-1: set point at 0 and at 3 (stamped with
// sample 3's time), sample 2 re-offered (measurement and control twice, the second control
// different so that "the first one" is checked), and loop "b" samples in between.
std::string WriteLog(const std::string& folder, int n, bool all_loops = false) {
  const std::string path = folder + "/log.sqlite";
  SampleLog log(path, SmallMeta("a", all_loops));
  Record(log, MakeSetPoint("a", 0.0, 1.0, 2.0));
  for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(n); ++k) {
    if (k == 3) Record(log, MakeSetPoint("a", 9.0, 1.5, 2.5));
    Record(log, MakeDisturbance("a", k), MakeMeasurement("a", k));
    if (all_loops) Record(log, MakeMeasurement("b", k + 100));
    if (k == 2) {
      Record(log, MakeMeasurement("a", k));  // re-offered
      neurodmc::ControlAction second = MakeControlAction("a", k);
      second.u({99.0, 99.0});
      Record(log, MakeControlAction("a", k), second);
    } else {
      Record(log, MakeControlAction("a", k));
    }
    Record(log, MakeStatus("a", k));
  }
  log.Close();
  return path;
}

TEST(LogRecordingTest, OneSamplePerSequenceNumberWithItsDisturbanceAndRecordedControl) {
  const std::string folder = TestFolder("replay-log");
  const Recording r = ReadLogRecording(WriteLog(folder, 6));
  EXPECT_EQ(r.loop_id, "a");
  EXPECT_EQ(r.time_unit, "min");
  EXPECT_EQ(r.sample_time, 3.0);
  EXPECT_EQ(r.input_names, (std::vector<std::string>{"R", "S"}));
  ASSERT_EQ(r.samples.size(), 6u);  // the re-offered sample 2 once
  for (std::uint64_t k = 0; k < 6; ++k) {
    const ReplaySample& s = r.samples[k];
    EXPECT_EQ(s.sequence_number, k);
    EXPECT_EQ(s.sample_time, 3.0 * static_cast<double>(k));
    EXPECT_EQ(s.measurement, MakeMeasurement("a", k).values());  // bit for bit
    EXPECT_EQ(s.applied_u, MakeMeasurement("a", k).applied_u()) << "the readback, recorded";
    ASSERT_TRUE(s.disturbance);
    EXPECT_EQ(*s.disturbance, MakeDisturbance("a", k).values());
    ASSERT_TRUE(s.recorded_u);
    EXPECT_EQ(*s.recorded_u, MakeControlAction("a", k).u()) << "the first control of " << k;
  }
}

TEST(LogRecordingTest, SetPointsGoBeforeTheSampleTheyStartAt) {
  const std::string folder = TestFolder("replay-log-sp");
  const Recording r = ReadLogRecording(WriteLog(folder, 6));
  for (const ReplaySample& s : r.samples) {
    if (s.sequence_number == 0) {
      ASSERT_TRUE(s.set_point);
      EXPECT_EQ(*s.set_point, (std::vector<double>{1.0, 2.0}));
    } else if (s.sequence_number == 3) {
      ASSERT_TRUE(s.set_point);
      EXPECT_EQ(*s.set_point, (std::vector<double>{1.5, 2.5}));
    } else {
      EXPECT_FALSE(s.set_point) << "sample " << s.sequence_number;
    }
  }
}

TEST(LogRecordingTest, ASetPointWithoutTimeGoesBeforeTheNextMeasurementToArrive) {
  const std::string folder = TestFolder("replay-log-nan");
  const std::string path = folder + "/log.sqlite";
  {
    SampleLog log(path, SmallMeta("a"));
    Record(log, MakeMeasurement("a", 0), MakeMeasurement("a", 1),
           MakeSetPoint("a", std::nan(""), 4.0, 5.0), MakeMeasurement("a", 2),
           MakeSetPoint("a", 1e9, 6.0, 7.0));  // after the last sample: dropped
  }
  const Recording r = ReadLogRecording(path);
  ASSERT_EQ(r.samples.size(), 3u);
  EXPECT_FALSE(r.samples[0].set_point);
  EXPECT_FALSE(r.samples[1].set_point);
  ASSERT_TRUE(r.samples[2].set_point);
  EXPECT_EQ(*r.samples[2].set_point, (std::vector<double>{4.0, 5.0}));
  EXPECT_FALSE(r.samples[0].recorded_u);  // no control was recorded
  EXPECT_FALSE(r.samples[0].disturbance);
}

TEST(LogRecordingTest, AnAllLoopsLogNeedsTheLoopChosen) {
  const std::string folder = TestFolder("replay-log-all");
  const std::string path = WriteLog(folder, 4, /*all_loops=*/true);
  try {
    ReadLogRecording(path);
    FAIL() << "no error";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("'a', 'b': choose one with --source-loop"),
              std::string::npos)
        << e.what();
  }
  const Recording b = ReadLogRecording(path, "b");
  ASSERT_EQ(b.samples.size(), 4u);
  EXPECT_EQ(b.samples.front().sequence_number, 100u);
  EXPECT_FALSE(b.samples.front().recorded_u);
  EXPECT_EQ(ReadLogRecording(path, "a").samples.size(), 4u);
}

// The message of the RecordingError that reading @p path (loop @p loop) throws.
std::string LogErrorOf(const std::string& path, const std::string& loop = {}) {
  try {
    ReadRecording(path, loop);
  } catch (const RecordingError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LogRecordingTest, WhatCannotBeReplayedIsAClearError) {
  const std::string folder = TestFolder("replay-log-bad");
  EXPECT_NE(LogErrorOf(folder + "/missing.sqlite").find("missing.sqlite: no such file"),
            std::string::npos);
  EXPECT_NE(LogErrorOf(folder).find("is a directory"), std::string::npos);

  const std::string path = WriteLog(folder, 3);
  EXPECT_NE(LogErrorOf(path, "nope").find("loop 'nope' is not in the log (it holds 'a')"),
            std::string::npos)
      << LogErrorOf(path, "nope");

  const std::string empty = folder + "/empty.sqlite";
  { SampleLog log(empty, SmallMeta("a")); }
  EXPECT_NE(LogErrorOf(empty).find("no measurement of loop 'a'"), std::string::npos)
      << LogErrorOf(empty);
  // Statuses and controls but not one measurement: still nothing to replay.
  const std::string no_measurement = folder + "/no_measurement.sqlite";
  {
    SampleLog log(no_measurement, SmallMeta("a"));
    Record(log, MakeControlAction("a", 0), MakeStatus("a", 0));
  }
  EXPECT_NE(LogErrorOf(no_measurement).find("no measurement of loop 'a'"), std::string::npos);

  // An SQLite file that is not a sample log.
  const std::string other = folder + "/other.sqlite";
  {
    monitor::SqliteDb db(other, monitor::SqliteDb::Mode::kCreate);
    db.Exec("CREATE TABLE t(x)");
  }
  EXPECT_NE(LogErrorOf(other).find("not a neurodmc-monitor sample log"), std::string::npos)
      << LogErrorOf(other);
}

TEST(LogRecordingTest, TheKindOfFileIsToldByItsFirstBytes) {
  const std::string folder = TestFolder("replay-kind");
  const std::string log = WriteLog(folder, 2);
  EXPECT_TRUE(IsSqliteFile(log));
  const std::string csv = folder + "/log.sqlite.csv";
  std::ofstream(csv) << "seq,time,y:a\n0,0,1\n";
  EXPECT_FALSE(IsSqliteFile(csv));
  EXPECT_EQ(ReadRecording(log).loop_id, "a");
  EXPECT_EQ(ReadRecording(csv).samples.size(), 1u);
  EXPECT_NE(LogErrorOf(csv, "a").find("a CSV recording holds one loop"), std::string::npos);
}

}  // namespace
}  // namespace neurodmc::replay
