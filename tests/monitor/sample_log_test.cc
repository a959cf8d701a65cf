#include "tools/monitor/sample_log.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>

#include "tests/monitor/monitor_test_support.h"
#include "tools/monitor/log_added_columns.h"
#include "tools/monitor/log_reader.h"
#include "tools/monitor/log_replay.h"
#include "tools/monitor/sqlite_db.h"

namespace neurodmc::monitor {
namespace {

using namespace std::chrono_literals;
using testing::MakeControlAction;
using testing::MakeDisturbance;
using testing::MakeMeasurement;
using testing::MakeSetPoint;
using testing::MakeStatus;
using testing::SmallMeta;
using testing::TestFolder;

std::int64_t Count(SqliteDb& db, const std::string& table) {
  return std::stoll(db.QueryText("SELECT COUNT(*) FROM " + table));
}

TEST(SampleLogTest, WritesEveryRowInWalModeReadableByASecondConnectionWhileOpen) {
  const std::string path = TestFolder("rows") + "/log.sqlite";
  SampleLog log(path, SmallMeta("loop-a"));
  for (std::uint64_t k = 0; k < 50; ++k) {
    log.Append(MakeMeasurement("loop-a", k));
    log.Append(MakeDisturbance("loop-a", k));
    log.Append(MakeControlAction("loop-a", k));
    log.Append(MakeStatus("loop-a", k));
  }
  log.Append(MakeSetPoint("loop-a", 0.0, 0.5, -0.5));
  ASSERT_TRUE(log.Flush(10s)) << log.error();
  EXPECT_EQ(log.written(), 201u);

  // Another connection, while the writer still has the file open.
  SqliteDb reader(path, SqliteDb::Mode::kReadOnly);
  EXPECT_EQ(reader.QueryText("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(Count(reader, "measurement"), 50);
  EXPECT_EQ(Count(reader, "disturbance"), 50);
  EXPECT_EQ(Count(reader, "control_action"), 50);
  EXPECT_EQ(Count(reader, "controller_status"), 50);
  EXPECT_EQ(Count(reader, "set_point"), 1);
  EXPECT_EQ(reader.QueryText("SELECT value FROM meta WHERE key = 'loop_id'"), "loop-a");
  // Vectors are JSON that SQLite itself can take apart.
  EXPECT_EQ(reader.QueryText("SELECT json_extract(r, '$[1]') FROM set_point"), "-0.5");
  EXPECT_EQ(reader.QueryText("SELECT seq FROM measurement ORDER BY rx DESC LIMIT 1"), "49");
  // rx is the arrival order across every table.
  EXPECT_EQ(reader.QueryText("SELECT rx FROM controller_status WHERE seq = 0"), "4");
  EXPECT_EQ(log.error(), "");
}

TEST(SampleLogTest, ReadsBackEverySampleExactlyInArrivalOrder) {
  const std::string path = TestFolder("read_back") + "/log.sqlite";
  std::vector<LogItem> items;
  for (std::uint64_t k = 0; k < 10; ++k) {
    items.emplace_back(MakeMeasurement("loop-a", k));
    items.emplace_back(MakeStatus("loop-a", k, k % 3 != 0));
    items.emplace_back(MakeControlAction("loop-b", k));
    items.emplace_back(MakeDisturbance("loop-a", k));
  }
  items.emplace_back(MakeSetPoint("loop-a", 1.5, 1.0 / 3.0, -0.0));
  // Values that SQLite cannot keep as REAL or JSON numbers go through too.
  neurodmc::Measurement odd = MakeMeasurement("loop-a", std::numeric_limits<std::uint64_t>::max());
  odd.values({std::nan(""), std::numeric_limits<double>::infinity(), -0.0});
  odd.sample_time(std::nan(""));
  items.emplace_back(odd);
  {
    SampleLog log(path, SmallMeta("loop-a"));
    for (const LogItem& item : items) log.Append(item);
  }  // the destructor commits everything and closes
  const SampleLogContents contents = ReadSampleLog(path);
  EXPECT_EQ(contents.meta.loop_id, "loop-a");
  EXPECT_EQ(contents.meta.shape.cycle_samples, 4);
  EXPECT_EQ(contents.meta.names.outputs, (std::vector<std::string>{"x_d", "x_b"}));
  EXPECT_EQ(contents.meta.units.inputs, (std::vector<std::string>{"lb/min", "lb/min"}));
  EXPECT_EQ(contents.meta_rows.count("finished_at"), 1u);
  ASSERT_EQ(contents.records.size(), items.size());
  for (std::size_t i = 0; i + 1 < items.size(); ++i) {
    EXPECT_EQ(contents.records[i].rx, i + 1);
    EXPECT_TRUE(contents.records[i].item == items[i]) << "record " << i;
  }
  const auto& back = std::get<neurodmc::Measurement>(contents.records.back().item);
  EXPECT_EQ(back.sequence_number(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_TRUE(std::isnan(back.sample_time()));
  ASSERT_EQ(back.values().size(), 3u);
  EXPECT_TRUE(std::isnan(back.values()[0]));
  EXPECT_EQ(back.values()[1], std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::signbit(back.values()[2]));
  EXPECT_EQ(contents.LoopIds(), (std::vector<std::string>{"loop-a", "loop-b"}));
  EXPECT_EQ(ReadSampleLog(path, "loop-b").records.size(), 10u);
}

TEST(SampleLogTest, AKilledWriterLeavesEveryCommittedSampleReadable) {
  const std::string path = TestFolder("kill") + "/log.sqlite";
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child records one sample at a time, tells the parent each time one is committed,
    // and never closes the log: the parent kills it with -9.
    close(pipe_fds[0]);
    SampleLog log(path, SmallMeta("loop-a"));
    for (std::uint64_t k = 0;; ++k) {
      log.Append(MakeMeasurement("loop-a", k));
      log.Append(MakeStatus("loop-a", k));
      if (!log.Flush(10s)) _exit(1);
      const std::uint64_t committed = k + 1;
      if (write(pipe_fds[1], &committed, sizeof committed) != sizeof committed) _exit(1);
    }
  }
  close(pipe_fds[1]);
  std::uint64_t committed = 0;
  while (committed < 200) {
    ASSERT_EQ(read(pipe_fds[0], &committed, sizeof committed),
              static_cast<ssize_t>(sizeof committed));
  }
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  close(pipe_fds[0]);

  // The writer never closed the file: the WAL is still there, and SQLite recovers it.
  EXPECT_TRUE(std::filesystem::exists(path + "-wal"));
  const SampleLogContents contents = ReadSampleLog(path);
  EXPECT_EQ(contents.meta_rows.count("finished_at"), 0u);
  EXPECT_TRUE(contents.run.finished_at.empty());
  std::uint64_t measurements = 0;
  for (const LogRecord& record : contents.records) {
    if (const auto* m = std::get_if<neurodmc::Measurement>(&record.item)) {
      EXPECT_EQ(m->sequence_number(), measurements);  // none missing, none out of order
      ++measurements;
    }
  }
  EXPECT_GE(measurements, committed);
  SqliteDb db(path, SqliteDb::Mode::kReadOnly);
  EXPECT_EQ(db.QueryText("PRAGMA integrity_check"), "ok");
}

TEST(SampleLogTest, TwoLogsNeverShareAFile) {
  const std::string path = TestFolder("lock") + "/log.sqlite";
  SampleLog first(path, SmallMeta("loop-a"));
  try {
    SampleLog second(path, SmallMeta("loop-a"));
    FAIL() << "a second log opened the same file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("another monitor"), std::string::npos) << e.what();
  }
  first.Append(MakeMeasurement("loop-a", 0));
  EXPECT_TRUE(first.Flush(10s));
}

std::size_t MeasurementsIn(const SampleLogContents& contents) {
  std::size_t n = 0;
  for (const LogRecord& record : contents.records) {
    n += std::holds_alternative<neurodmc::Measurement>(record.item) ? 1 : 0;
  }
  return n;
}

TEST(SampleLogTest, AnExistingLogGetsANewRunAndKeepsEveryEarlierRow) {
  const std::string path = TestFolder("append") + "/sub/dir/log.sqlite";  // folders made
  {
    SampleLog log(path, SmallMeta("loop-a"), {"neurodmc-monitor --first"});
    EXPECT_EQ(log.run().id, 1);
    for (std::uint64_t k = 0; k < 5; ++k) log.Append(MakeMeasurement("loop-a", k));
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".lock")) << "a closed log leaves no lock file";
  {
    SampleLog log(path, SmallMeta("loop-a"), {"neurodmc-monitor --second"});
    EXPECT_EQ(log.run().id, 2);
    EXPECT_EQ(log.run().first_rx, 6u);  // after the 5 rows of run 1
    for (std::uint64_t k = 0; k < 3; ++k) log.Append(MakeMeasurement("loop-a", 100 + k));
  }
  const SampleLogContents last = ReadSampleLog(path);
  ASSERT_EQ(last.runs.size(), 2u);
  EXPECT_EQ(last.run.id, 2);
  EXPECT_EQ(MeasurementsIn(last), 3u);
  EXPECT_EQ(std::get<neurodmc::Measurement>(last.records.front().item).sequence_number(), 100u);
  EXPECT_EQ(last.runs[0].command, "neurodmc-monitor --first");
  EXPECT_EQ(last.runs[1].command, "neurodmc-monitor --second");
  EXPECT_FALSE(last.runs[0].finished_at.empty());
  EXPECT_FALSE(last.runs[1].finished_at.empty());
  const SampleLogContents first = ReadSampleLog(path, "", 1);
  EXPECT_EQ(MeasurementsIn(first), 5u);
  EXPECT_THROW(ReadSampleLog(path, "", 3), std::runtime_error);
  SqliteDb db(path, SqliteDb::Mode::kReadOnly);
  EXPECT_EQ(Count(db, "measurement"), 8);
  EXPECT_EQ(db.QueryText("PRAGMA integrity_check"), "ok");
}

// Every field of a joined sample, exactly (17 significant digits), for comparisons.
std::string JoinedText(const JoinedSample& s) {
  std::ostringstream text;
  text << std::setprecision(17) << s.sequence_number << ' ' << s.sample_time << ' ' << s.accepted
       << s.in_ise;
  for (const Eigen::VectorXd* v : {&s.y, &s.r, &s.d, &s.u, &s.u_dmc, &s.u_network, &s.delta_u_model,
                                   &s.delta_u_disturbance, &s.disturbance_estimate, &s.cv_state}) {
    text << " [" << v->transpose() << ']';
  }
  return text.str();
}

TEST(SampleLogTest, AWindowReadsOnlyItsStretchAndJoinsItAsTheWholeLogDoes) {
  const std::string path = TestFolder("window") + "/log.sqlite";
  {
    SampleLog log(path, SmallMeta("loop-a"));
    log.Append(MakeSetPoint("loop-a", 0.0, 1.0, 2.0));
    for (std::uint64_t k = 0; k < 400; ++k) {
      log.Append(MakeDisturbance("loop-a", k));
      log.Append(MakeMeasurement("loop-a", k));
      log.Append(MakeMeasurement("loop-b", k));  // another loop's, never read
      log.Append(MakeControlAction("loop-a", k));
      log.Append(MakeStatus("loop-a", k));
    }
  }
  const SampleLogContents all = ReadSampleLog(path, "loop-a");
  const SampleLogContents window = ReadSampleLog(path, "loop-a", 0, SeqWindow{200, 219});
  // From the measurement of 200 − 64 up to the status of 219 + 65, which is not read (the
  // measurement of that sample came before it, and is).
  EXPECT_EQ(MeasurementsIn(window), (219u + 65) - (200 - 64) + 1);
  EXPECT_LT(window.records.size(), all.records.size() / 2);
  const ReplayedLoop whole = ReplayLoop(all, all.meta.shape, "loop-a");
  const ReplayedLoop part = ReplayLoop(window, window.meta.shape, "loop-a");
  const auto in_window = [](const std::vector<JoinedSample>& joined) {
    std::vector<std::string> kept;
    for (const JoinedSample& s : joined) {
      if (s.sequence_number >= 200 && s.sequence_number <= 219) {
        kept.push_back(JoinedText(s));
      }
    }
    return kept;
  };
  EXPECT_EQ(in_window(part.joined), in_window(whole.joined));
  EXPECT_EQ(in_window(part.joined).size(), 20u);
  // The first samples have no margin before them; past the end there is nothing.
  EXPECT_EQ(MeasurementsIn(ReadSampleLog(path, "loop-a", 0, SeqWindow{0, 9})), 75u);
  EXPECT_EQ(MeasurementsIn(ReadSampleLog(path, "loop-a", 0, SeqWindow{900, 999})), 0u);
}

TEST(SampleLogTest, AnotherRecordingIsRefusedUnlessItMayReplaceTheFile) {
  const std::string path = TestFolder("other_recording") + "/log.sqlite";
  {
    SampleLog log(path, SmallMeta("old"));
    for (std::uint64_t k = 0; k < 5; ++k) log.Append(MakeMeasurement("old", k));
  }
  try {
    SampleLog log(path, SmallMeta("new"));
    FAIL() << "a log of another loop was appended to";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds another recording (loop_id 'old'"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("--overwrite"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadSampleLog(path).records.size(), 5u) << "the refused run touched the log";
  {
    SampleLog log(path, SmallMeta("new"), {"", /*replace_existing=*/true});
    log.Append(MakeMeasurement("new", 0));
  }
  const SampleLogContents contents = ReadSampleLog(path);
  EXPECT_EQ(contents.meta.loop_id, "new");
  EXPECT_EQ(contents.runs.size(), 1u);
  ASSERT_EQ(contents.records.size(), 1u);
}

TEST(SampleLogTest, AFileThatIsNotALogIsRefusedAndLeftAsItWas) {
  const std::string path = TestFolder("not_a_log") + "/notes.sqlite";
  { std::ofstream(path) << "my notes\n"; }
  try {
    SampleLog log(path, SmallMeta("loop-a"));
    FAIL() << "a text file was taken for a log";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("is not a neurodmc-monitor sample log"), std::string::npos)
        << e.what();
  }
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "my notes\n");
}

// Found by tests/fuzz: a damaged vector cell made DecodeVector's invalid_argument escape
// ReadSampleLog, which declares runtime_error only, and neurodmc-monitor export ended in
// std::terminate. It is a runtime_error naming the file, the table and the row.
TEST(SampleLogTest, ADamagedCellIsRefusedWithItsPlace) {
  const std::string path = TestFolder("damaged_cell") + "/log.sqlite";
  {
    SampleLog log(path, SmallMeta("loop-a"));
    for (std::uint64_t k = 0; k < 3; ++k) log.Append(MakeMeasurement("loop-a", k));
  }
  {
    SqliteDb db(path, SqliteDb::Mode::kReadWrite);
    db.Exec("UPDATE measurement SET y = '[0.5,-0.2^' WHERE seq = 1");
  }
  try {
    static_cast<void>(ReadSampleLog(path));
    FAIL() << "a damaged cell was read";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("table measurement"), std::string::npos) << what;
    EXPECT_NE(what.find("not a vector of numbers"), std::string::npos) << what;
  }
}

TEST(SampleLogTest, AVersionOneLogReadsAsOneRunAndIsAppendedTo) {
  const std::string path = TestFolder("version_one") + "/log.sqlite";
  {
    SampleLog log(path, SmallMeta("loop-a"));
    for (std::uint64_t k = 0; k < 4; ++k) log.Append(MakeMeasurement("loop-a", k));
  }
  {  // what a monitor of schema version 1 left: no run table
    SqliteDb db(path, SqliteDb::Mode::kReadWrite);
    db.Exec("DROP TABLE run; UPDATE meta SET value = '1' WHERE key = 'schema_version'");
  }
  const SampleLogContents old = ReadSampleLog(path);
  ASSERT_EQ(old.runs.size(), 1u);
  EXPECT_EQ(MeasurementsIn(old), 4u);
  EXPECT_FALSE(old.run.finished_at.empty());
  {
    SampleLog log(path, SmallMeta("loop-a"));
    EXPECT_EQ(log.run().id, 2);
    log.Append(MakeMeasurement("loop-a", 4));
  }
  EXPECT_EQ(MeasurementsIn(ReadSampleLog(path, "", 1)), 4u);
  EXPECT_EQ(MeasurementsIn(ReadSampleLog(path, "", 2)), 1u);
}

// A log of schema version 2 has no readback columns: read, its measurements carry none
// (not known); appended to, it gains them, and the old rows still read as not known.
TEST(SampleLogTest, AVersionTwoLogReadsWithoutReadbackAndIsAppendedTo) {
  const std::string path = TestFolder("version_two") + "/log.sqlite";
  {
    SampleLog log(path, SmallMeta("loop-a"));
    for (std::uint64_t k = 0; k < 3; ++k) log.Append(MakeMeasurement("loop-a", k));
  }
  {  // what a monitor of schema version 2 left: no version-3 columns
    SqliteDb db(path, SqliteDb::Mode::kReadWrite);
    db.Exec("ALTER TABLE measurement DROP COLUMN applied_u");
    for (const char* column : kVersionThreeStatusColumns) {
      db.Exec(std::string("ALTER TABLE controller_status DROP COLUMN ") + column);
    }
    db.Exec("UPDATE meta SET value = '2' WHERE key = 'schema_version'");
  }
  const SampleLogContents old = ReadSampleLog(path);
  ASSERT_EQ(MeasurementsIn(old), 3u);
  for (const LogRecord& record : old.records) {
    if (const auto* m = std::get_if<neurodmc::Measurement>(&record.item)) {
      EXPECT_TRUE(m->applied_u().empty());
    }
  }
  {
    SampleLog log(path, SmallMeta("loop-a"));
    log.Append(MakeMeasurement("loop-a", 3));
  }
  const SampleLogContents both = ReadSampleLog(path, "", 2);
  ASSERT_EQ(MeasurementsIn(both), 1u);
  for (const LogRecord& record : both.records) {
    if (const auto* m = std::get_if<neurodmc::Measurement>(&record.item)) {
      EXPECT_EQ(m->applied_u(), MakeMeasurement("loop-a", 3).applied_u());
    }
  }
  for (const LogRecord& record : ReadSampleLog(path, "", 1).records) {
    if (const auto* m = std::get_if<neurodmc::Measurement>(&record.item)) {
      EXPECT_TRUE(m->applied_u().empty()) << "an old row gained a readback";
    }
  }
}

// A log of schema version 3 has no learning-watch columns: its statuses read as no warning
// and no scales; appended to, it gains them.
TEST(SampleLogTest, AVersionThreeLogReadsWithoutLearningWarningsAndIsAppendedTo) {
  const std::string path = TestFolder("version_three") + "/log.sqlite";
  auto watched = [](std::uint64_t k) {
    neurodmc::ControllerStatus s = MakeStatus("loop-a", k);
    s.learning_warnings(3);
    s.network_output_at_bound({true, false});
    s.network_output_scale({0.5, 0.3});
    s.network_input_scale({0.25});
    return s;
  };
  {
    SampleLog log(path, SmallMeta("loop-a"));
    for (std::uint64_t k = 0; k < 3; ++k) log.Append(watched(k));
  }
  {  // what a monitor of schema version 3 left: no version-4 (nor version-5) columns
    SqliteDb db(path, SqliteDb::Mode::kReadWrite);
    for (const AddedColumn& column : kVersionFiveStatusColumns) {
      db.Exec(std::string("ALTER TABLE controller_status DROP COLUMN ") + column.name);
    }
    for (const AddedColumn& column : kVersionFourStatusColumns) {
      db.Exec(std::string("ALTER TABLE controller_status DROP COLUMN ") + column.name);
    }
    db.Exec("UPDATE meta SET value = '3' WHERE key = 'schema_version'");
  }
  const auto statuses_of = [](const SampleLogContents& contents) {
    std::vector<neurodmc::ControllerStatus> statuses;
    for (const LogRecord& record : contents.records) {
      if (const auto* s = std::get_if<neurodmc::ControllerStatus>(&record.item)) {
        statuses.push_back(*s);
      }
    }
    return statuses;
  };
  const auto old = statuses_of(ReadSampleLog(path));
  ASSERT_EQ(old.size(), 3u);
  for (const auto& s : old) {
    EXPECT_EQ(s.learning_warnings(), 0u);
    EXPECT_TRUE(s.network_output_at_bound().empty());
    EXPECT_TRUE(s.network_output_scale().empty());
    EXPECT_TRUE(s.network_input_scale().empty());
  }
  {
    SampleLog log(path, SmallMeta("loop-a"));
    log.Append(watched(3));
  }
  const auto both = statuses_of(ReadSampleLog(path, "", 2));
  ASSERT_EQ(both.size(), 1u);
  EXPECT_EQ(both[0].learning_warnings(), 3u);
  EXPECT_EQ(both[0].network_output_at_bound(), (std::vector<bool>{true, false}));
  EXPECT_EQ(both[0].network_output_scale(), (std::vector<double>{0.5, 0.3}));
  EXPECT_EQ(both[0].network_input_scale(), (std::vector<double>{0.25}));
  EXPECT_EQ(statuses_of(ReadSampleLog(path, "", 1))[0].learning_warnings(), 0u);
}

// A log of schema version 4 has no bad-reading columns: its statuses read with the CV states
// not known and no bad reads; appended to, it gains them.
TEST(SampleLogTest, AVersionFourLogReadsWithoutCvStatesAndIsAppendedTo) {
  const std::string path = TestFolder("version_four") + "/log.sqlite";
  auto predicted = [](std::uint64_t k) {
    neurodmc::ControllerStatus s = MakeStatus("loop-a", k);
    s.cv_state({2, 1});
    s.bad_reads(7);
    return s;
  };
  {
    SampleLog log(path, SmallMeta("loop-a"));
    for (std::uint64_t k = 0; k < 2; ++k) log.Append(predicted(k));
  }
  {
    SqliteDb db(path, SqliteDb::Mode::kReadWrite);
    for (const AddedColumn& column : kVersionFiveStatusColumns) {
      db.Exec(std::string("ALTER TABLE controller_status DROP COLUMN ") + column.name);
    }
    db.Exec("UPDATE meta SET value = '4' WHERE key = 'schema_version'");
  }
  auto first_status = [](const SampleLogContents& contents) {
    for (const LogRecord& record : contents.records) {
      if (const auto* s = std::get_if<neurodmc::ControllerStatus>(&record.item)) return *s;
    }
    return neurodmc::ControllerStatus();
  };
  const neurodmc::ControllerStatus old = first_status(ReadSampleLog(path));
  EXPECT_TRUE(old.cv_state().empty());
  EXPECT_EQ(old.bad_reads(), 0u);
  EXPECT_EQ(old.learning(), true);  // the other columns still where they were
  {
    SampleLog log(path, SmallMeta("loop-a"));
    log.Append(predicted(2));
  }
  const neurodmc::ControllerStatus added = first_status(ReadSampleLog(path, "", 2));
  EXPECT_EQ(added.cv_state(), (std::vector<std::uint8_t>{2, 1}));
  EXPECT_EQ(added.bad_reads(), 7u);
}

TEST(SampleLogTest, RecordsCyclesAndRefusesWhatIsNotALog) {
  const std::string folder = TestFolder("cycles");
  {
    SampleLog log(folder + "/log.sqlite", SmallMeta("loop-a"));
    CycleRecord cycle{
        "loop-a", 3, 8, 4, Eigen::Vector2d(0.1, 1.0 / 3.0), Eigen::Vector2d(0.5, 0.25)};
    log.Append(cycle);
  }
  SqliteDb db(folder + "/log.sqlite", SqliteDb::Mode::kReadOnly);
  EXPECT_EQ(db.QueryText("SELECT ise FROM cycle_ise"), "[0.1,0.3333333333333333]");
  EXPECT_EQ(db.QueryText("SELECT cycle || ',' || first_seq || ',' || samples FROM cycle_ise"),
            "3,8,4");
  const auto contents = ReadSampleLog(folder + "/log.sqlite");
  ASSERT_EQ(contents.records.size(), 1u);
  const auto& back = std::get<CycleRecord>(contents.records[0].item);
  EXPECT_EQ(back.ise(1), 1.0 / 3.0);
  EXPECT_EQ(back.cycle, 3u);

  {
    SqliteDb other(folder + "/other.sqlite", SqliteDb::Mode::kCreate);
    other.Exec("CREATE TABLE t(x)");
  }
  EXPECT_THROW(ReadSampleLog(folder + "/other.sqlite"), std::runtime_error);
  EXPECT_THROW(ReadSampleLog(folder + "/missing.sqlite"), std::runtime_error);
}

}  // namespace
}  // namespace neurodmc::monitor
