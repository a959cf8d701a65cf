// Reading a CSV recording: the columns by their headers, empty fields, the set point sent
// where it changes, the monitor's exported trace.csv read back to the same numbers as the
// log it came from, and the errors with file and line.
#include "tools/replay/csv_recording.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "tests/monitor/monitor_test_support.h"
#include "tools/monitor/log_export.h"
#include "tools/monitor/sample_log.h"
#include "tools/replay/log_recording.h"

namespace neurodmc::replay {
namespace {

using monitor::testing::TestFolder;

std::string WriteCsv(const std::string& folder, const std::string& text) {
  const std::string path = folder + "/rec.csv";
  std::ofstream(path) << text;
  return path;
}

std::string CsvErrorOf(const std::string& path) {
  try {
    ReadCsvRecording(path);
  } catch (const RecordingError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CsvRecordingTest, ColumnsAreFoundByTheirHeadersInAnyOrder) {
  const std::string folder = TestFolder("replay-csv");
  // Rows out of order, an extra column, CRLF line ends, a row without a measurement.
  const std::string path = WriteCsv(folder,
                                    "u:R,time,note,y:x1,seq,y:x2,d:F,r:x1,r:x2\r\n"
                                    "0.5,3,hi,1.25,1,-2,0.1,7,8\r\n"
                                    ",0,,0.1,0,0.2,,7,8\r\n"
                                    ",6,,,2,,,9,8\r\n"
                                    "1e-300,9,,3,3,4,0.3,9,8\r\n");
  const Recording r = ReadCsvRecording(path);
  EXPECT_EQ(r.input_names, (std::vector<std::string>{"R"}));
  EXPECT_EQ(r.skipped, 1u);
  ASSERT_EQ(r.samples.size(), 3u);
  EXPECT_EQ(r.samples[0].sequence_number, 0u);
  EXPECT_EQ(r.samples[0].measurement, (std::vector<double>{0.1, 0.2}));
  EXPECT_FALSE(r.samples[0].disturbance);
  EXPECT_FALSE(r.samples[0].recorded_u);
  EXPECT_EQ(r.samples[1].sequence_number, 1u);
  EXPECT_EQ(r.samples[1].sample_time, 3.0);
  EXPECT_EQ(r.samples[1].measurement, (std::vector<double>{1.25, -2.0}));
  EXPECT_EQ(*r.samples[1].disturbance, (std::vector<double>{0.1}));
  EXPECT_EQ(*r.samples[1].recorded_u, (std::vector<double>{0.5}));
  EXPECT_EQ(*r.samples[2].recorded_u, (std::vector<double>{1e-300}));
  EXPECT_EQ(r.sample_time, 3.0);
  // The set point: at the first sample, not again when unchanged, and the change made on
  // the skipped row 2 is sent with sample 3.
  ASSERT_TRUE(r.samples[0].set_point);
  EXPECT_EQ(*r.samples[0].set_point, (std::vector<double>{7.0, 8.0}));
  EXPECT_FALSE(r.samples[1].set_point);
  ASSERT_TRUE(r.samples[2].set_point);
  EXPECT_EQ(*r.samples[2].set_point, (std::vector<double>{9.0, 8.0}));
}

TEST(CsvRecordingTest, TheMonitorsExportReadsBackAsTheLogItCameFrom) {
  const std::string folder = TestFolder("replay-csv-export");
  const std::string db = folder + "/log.sqlite";
  {
    monitor::SampleLog log(db, monitor::testing::SmallMeta("a"));
    for (std::uint64_t k = 0; k < 9; ++k) {
      log.Append(monitor::testing::MakeDisturbance("a", k));
      log.Append(monitor::testing::MakeMeasurement("a", k));
      log.Append(monitor::testing::MakeControlAction("a", k));
      log.Append(monitor::testing::MakeStatus("a", k));
    }
  }
  monitor::ExportOptions options;
  options.out_dir = folder + "/export";
  options.plots = false;
  const monitor::ExportResult exported = monitor::ExportSampleLog(db, options);
  const Recording from_csv = ReadCsvRecording(exported.loops.at(0).trace_csv);
  const Recording from_log = ReadLogRecording(db);
  ASSERT_EQ(from_csv.samples.size(), 9u);
  ASSERT_EQ(from_log.samples.size(), 9u);
  EXPECT_EQ(from_csv.input_names, from_log.input_names);
  for (std::size_t i = 0; i < 9; ++i) {
    const ReplaySample& c = from_csv.samples[i];
    const ReplaySample& l = from_log.samples[i];
    EXPECT_EQ(c.sequence_number, l.sequence_number);
    EXPECT_EQ(c.sample_time, l.sample_time);
    EXPECT_EQ(c.measurement, l.measurement) << i;  // exact text: bit for bit
    EXPECT_EQ(c.disturbance, l.disturbance) << i;
    EXPECT_EQ(c.recorded_u, l.recorded_u) << i;
    // trace.csv's r is the set point the controller reported (its status).
    const std::vector<double> r = monitor::testing::SetPointAt(i);
    const bool changed = i == 0 || r != monitor::testing::SetPointAt(i - 1);
    EXPECT_EQ(c.set_point.has_value(), changed) << i;
    if (c.set_point) {
      EXPECT_EQ(*c.set_point, r) << i;
    }
  }
}

TEST(CsvRecordingTest, BadFilesAreErrorsWithTheLine) {
  const std::string folder = TestFolder("replay-csv-bad");
  EXPECT_NE(CsvErrorOf(folder + "/none.csv").find("cannot open"), std::string::npos);
  EXPECT_NE(CsvErrorOf(WriteCsv(folder, "")).find("empty file"), std::string::npos);
  EXPECT_NE(CsvErrorOf(WriteCsv(folder, "time,y:a\n")).find("no 'seq' column"), std::string::npos);
  EXPECT_NE(CsvErrorOf(WriteCsv(folder, "seq,time\n")).find("no 'y:NAME' column"),
            std::string::npos);
  EXPECT_NE(CsvErrorOf(WriteCsv(folder, "seq,time,y:a\n")).find("no row with a measurement"),
            std::string::npos);
  EXPECT_NE(CsvErrorOf(WriteCsv(folder, "seq,time,y:a\n0,0,1\n1,3,x1\n"))
                .find("rec.csv:3: bad number 'x1' for y:a"),
            std::string::npos)
      << CsvErrorOf(WriteCsv(folder, "seq,time,y:a\n0,0,1\n1,3,x1\n"));
  EXPECT_NE(CsvErrorOf(WriteCsv(folder, "seq,time,y:a,y:b\n0,0,1,\n"))
                .find("1 of the y fields are empty"),
            std::string::npos);
  EXPECT_NE(CsvErrorOf(WriteCsv(folder, "seq,time,y:a\n0,0,1\n0,3,2\n")).find("appears twice"),
            std::string::npos);
  EXPECT_NE(CsvErrorOf(WriteCsv(folder, "seq,time,y:a\n-1,0,1\n")).find("non-negative integer"),
            std::string::npos);
  EXPECT_NE(CsvErrorOf(WriteCsv(folder, "seq,time,y:a\n1.5,0,1\n")).find("non-negative integer"),
            std::string::npos);
}

}  // namespace
}  // namespace neurodmc::replay
