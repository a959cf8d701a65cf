#include "tools/monitor/sample_log.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "tools/monitor/log_added_columns.h"
#include "tools/monitor/sqlite_db.h"
#include "tools/monitor/vector_text.h"

namespace neurodmc::monitor {

namespace {

constexpr char kSchema[] = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE measurement(rx INTEGER PRIMARY KEY, received_at REAL NOT NULL,
  loop_id TEXT NOT NULL, seq INTEGER NOT NULL, t REAL, y TEXT NOT NULL,
  applied_u TEXT NOT NULL DEFAULT '[]');
CREATE TABLE disturbance(rx INTEGER PRIMARY KEY, received_at REAL NOT NULL,
  loop_id TEXT NOT NULL, seq INTEGER NOT NULL, t REAL, d TEXT NOT NULL);
CREATE TABLE set_point(rx INTEGER PRIMARY KEY, received_at REAL NOT NULL,
  loop_id TEXT NOT NULL, t REAL, r TEXT NOT NULL);
CREATE TABLE control_action(rx INTEGER PRIMARY KEY, received_at REAL NOT NULL,
  loop_id TEXT NOT NULL, seq INTEGER NOT NULL, t REAL,
  u TEXT NOT NULL, u_dmc TEXT NOT NULL, u_network TEXT NOT NULL);
CREATE TABLE controller_status(rx INTEGER PRIMARY KEY, received_at REAL NOT NULL,
  loop_id TEXT NOT NULL, seq INTEGER NOT NULL, t REAL,
  delta_u_model TEXT NOT NULL, delta_u_disturbance TEXT NOT NULL,
  disturbance_estimate TEXT NOT NULL, setpoint TEXT NOT NULL,
  accepted INTEGER NOT NULL, learning INTEGER NOT NULL, auto_mode INTEGER NOT NULL,
  training_error REAL, compute_time_us REAL,
  samples INTEGER NOT NULL, rejected INTEGER NOT NULL, late INTEGER NOT NULL,
  held INTEGER NOT NULL DEFAULT 0, overridden INTEGER NOT NULL DEFAULT 0,
  readback INTEGER NOT NULL DEFAULT 0, learning_paused INTEGER NOT NULL DEFAULT 0,
  rollbacks INTEGER NOT NULL DEFAULT 0, constrained INTEGER NOT NULL DEFAULT 0,
  qp_failures INTEGER NOT NULL DEFAULT 0, guarded INTEGER NOT NULL DEFAULT 0,
  learning_warnings INTEGER NOT NULL DEFAULT 0,
  network_output_at_bound TEXT NOT NULL DEFAULT '[]',
  network_output_scale TEXT NOT NULL DEFAULT '[]',
  network_input_scale TEXT NOT NULL DEFAULT '[]',
  cv_state TEXT NOT NULL DEFAULT '[]', bad_reads INTEGER NOT NULL DEFAULT 0);
CREATE TABLE cycle_ise(rx INTEGER PRIMARY KEY, received_at REAL NOT NULL,
  loop_id TEXT NOT NULL, cycle INTEGER NOT NULL, first_seq INTEGER NOT NULL,
  samples INTEGER NOT NULL, ise TEXT NOT NULL, ise_total REAL, dud_rms TEXT NOT NULL);
CREATE INDEX measurement_loop_seq ON measurement(loop_id, seq);
CREATE INDEX disturbance_loop_seq ON disturbance(loop_id, seq);
CREATE INDEX set_point_loop ON set_point(loop_id);
CREATE INDEX control_action_loop_seq ON control_action(loop_id, seq);
CREATE INDEX controller_status_loop_seq ON controller_status(loop_id, seq);
CREATE INDEX cycle_ise_loop_cycle ON cycle_ise(loop_id, cycle);
)sql";

// uint64 → SQLite's int64, bit for bit (values ≥ 2^63 read back negative in SQL).
std::int64_t AsInt64(std::uint64_t value) { return static_cast<std::int64_t>(value); }

std::vector<double> ToStd(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// A wire sequence<boolean> as 0 and 1, for the JSON list text of a column.
std::vector<double> FlagsAsDoubles(const std::vector<bool>& flags) {
  return {flags.begin(), flags.end()};
}

double WallClockSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

struct SampleLog::Statements {
  explicit Statements(SqliteDb& db)
      : begin(db, "BEGIN"),
        commit(db, "COMMIT"),
        meta(db, "INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)"),
        measurement(db, "INSERT INTO measurement VALUES (?, ?, ?, ?, ?, ?, ?)"),
        disturbance(db, "INSERT INTO disturbance VALUES (?, ?, ?, ?, ?, ?)"),
        set_point(db, "INSERT INTO set_point VALUES (?, ?, ?, ?, ?)"),
        control_action(db, "INSERT INTO control_action VALUES (?, ?, ?, ?, ?, ?, ?, ?)"),
        controller_status(
            db,
            "INSERT INTO controller_status VALUES "
            "(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
            "?, ?, ?, ?, ?, ?)"),
        cycle_ise(db, "INSERT INTO cycle_ise VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)") {}
  SqliteStatement begin, commit, meta, measurement, disturbance, set_point, control_action,
      controller_status, cycle_ise;
};

SampleLog::SampleLog(const std::string& path, const LogMeta& meta, const RecordingRun& recording)
    : path_(path) {
  const std::filesystem::path file(path);
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  // Two monitors writing one file would corrupt each other's record: the lock says who owns
  // it. flock is released by the kernel when the process dies, even by kill -9.
  lock_path_ = path + ".lock";
  lock_fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) {
    throw std::runtime_error(lock_path_ + ": cannot create the lock file: " + std::strerror(errno));
  }
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    throw std::runtime_error(path + " is being recorded by another monitor (lock " + lock_path_ +
                             "); give this one another --db");
  }
  try {
    const bool append = std::filesystem::exists(path) && !recording.replace_existing;
    if (!append) {
      for (const char* suffix : {"", "-wal", "-shm", "-journal"})
        std::filesystem::remove(path + suffix);
    }
    db_ = std::make_unique<SqliteDb>(path, SqliteDb::Mode::kCreate);
    if (append) CheckAppendable(*db_, meta);  // before anything is written to it
    if (db_->QueryText("PRAGMA journal_mode=WAL") != "wal") {
      throw std::runtime_error(path + ": SQLite refused WAL mode");
    }
    db_->Exec("PRAGMA synchronous=NORMAL");
    // A checkpoint every 10,000 pages (40 MiB of WAL) instead of 1,000, and a page cache of
    // up to 64 MiB: with 1000 loops the (loop_id, seq) indexes dirty pages all over the file,
    // and the default checkpointed them again and again (neurodmc-bench-core's recorder:
    // 19-24k → 26-27k loop-samples a second).
    db_->Exec("PRAGMA wal_autocheckpoint=10000");
    db_->Exec("PRAGMA cache_size=-65536");
    db_->Exec("BEGIN");
    if (!append) db_->Exec(kSchema);
    EnsureRunTable(*db_);
    AddVersionThreeColumns(*db_);  // an older log appended to becomes version 5
    AddVersionFourColumns(*db_);
    AddVersionFiveColumns(*db_);
    statements_ = std::make_unique<Statements>(*db_);
    for (const auto& [key, value] : meta.ToRows()) {
      statements_->meta.Bind(1, key);
      statements_->meta.Bind(2, value);
      statements_->meta.Step();
      statements_->meta.Reset();
    }
    db_->Exec("DELETE FROM meta WHERE key = 'finished_at'");  // this run has not finished
    run_ = BeginRun(*db_, meta.started_at, recording.command, meta.config);
    appended_ = run_.first_rx - 1;  // rx goes on where the earlier runs ended
    db_->Exec("COMMIT");
  } catch (...) {
    statements_.reset();
    db_.reset();
    ::close(lock_fd_);
    throw;
  }
  writer_ = std::thread([this] { WriterLoop(); });
}

void SampleLog::CheckAppendable(SqliteDb& db, const LogMeta& meta) const {
  const std::string advice = ": give another --db, or --overwrite to replace it";
  std::map<std::string, std::string> rows;
  try {
    if (!db.HasTable("meta") || !db.HasTable("measurement")) {
      throw std::runtime_error("no meta or measurement table");
    }
    SqliteStatement q(db, "SELECT key, value FROM meta");
    while (q.Step()) rows[q.ColumnText(0)] = q.ColumnText(1);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path_ + " exists and is not a neurodmc-monitor sample log (" +
                             e.what() + ")" + advice);
  }
  const std::string version = rows["schema_version"];
  if (version != "1" && version != "2" && version != "3" && version != "4" &&
      version != std::to_string(kSampleLogSchemaVersion)) {
    throw std::runtime_error(path_ + " is a sample log of schema version " + version +
                             ", this build appends to versions 1 to " +
                             std::to_string(kSampleLogSchemaVersion) + advice);
  }
  // What makes the rows of two runs the same kind of record.
  static constexpr const char* kSameRecording[] = {"loop_id",         "all_loops",   "num_outputs",
                                                   "num_inputs",      "sample_time", "time_unit",
                                                   "num_disturbances"};
  const std::map<std::string, std::string> ours = meta.ToRows();
  for (const char* key : kSameRecording) {
    const std::string& value = ours.at(key);
    if (rows[key] != value) {
      throw std::runtime_error(path_ + " holds another recording (" + key + " '" + rows[key] +
                               "', this one's is '" + value + "')" + advice);
    }
  }
}

SampleLog::~SampleLog() { Close(); }

std::uint64_t SampleLog::Append(LogItem item) {
  const double now = WallClockSeconds();
  std::uint64_t rx = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return 0;
    rx = ++appended_;
    queue_.push_back(LogRecord{rx, now, std::move(item)});
  }
  queued_.notify_one();
  return rx;
}

bool SampleLog::Flush(std::chrono::nanoseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::uint64_t target = appended_;
  const bool done = written_.wait_for(lock, timeout, [&] { return written_count_ >= target; });
  return done && error_.empty();
}

void SampleLog::Close() {
  std::string finished_at;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return;
    closed_ = true;
    // The last row of a run that ended cleanly; a log without it was cut short.
    finished_at = NowIso8601();
    queue_.push_back(LogRecord{0, WallClockSeconds(), MetaRecord{"finished_at", finished_at}});
    stopping_ = true;
  }
  queued_.notify_one();
  if (writer_.joinable()) writer_.join();
  if (db_) {
    try {  // the writer is done: this thread has the connection to itself
      EndRun(*db_, run_.id, finished_at);
    } catch (const std::exception& e) {
      spdlog::error("sample log: cannot mark run {} finished: {}", run_.id, e.what());
    }
  }
  statements_.reset();
  db_.reset();  // the last connection: SQLite checkpoints the WAL into the main file
  if (lock_fd_ >= 0) {
    // Removed while still locked, so that no other monitor can have locked it meanwhile.
    std::error_code ignored;
    std::filesystem::remove(lock_path_, ignored);
    ::close(lock_fd_);
  }
  lock_fd_ = -1;
}

std::uint64_t SampleLog::appended() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return appended_;
}

std::uint64_t SampleLog::written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_count_;
}

std::string SampleLog::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

void SampleLog::WriterLoop() {
  std::vector<LogRecord> batch;
  while (true) {
    bool stop = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      queued_.wait(lock, [&] { return !queue_.empty() || stopping_; });
      batch.swap(queue_);
      stop = stopping_;
    }
    if (!batch.empty()) {
      try {
        WriteBatch(batch);
      } catch (const std::exception& e) {
        try {
          db_->Exec("ROLLBACK");
        } catch (const std::exception&) {
        }
        std::lock_guard<std::mutex> lock(mutex_);
        if (error_.empty()) {
          error_ = e.what();
          spdlog::error("sample log: {} (later samples may be lost)", error_);
        }
      }
      std::uint64_t samples = 0;
      for (const LogRecord& record : batch) samples += record.rx > 0 ? 1 : 0;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        written_count_ += samples;
      }
      written_.notify_all();
      batch.clear();
    }
    if (stop) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (queue_.empty()) break;
    }
  }
}

void SampleLog::WriteBatch(const std::vector<LogRecord>& batch) {
  Statements& s = *statements_;
  s.begin.Step();
  s.begin.Reset();
  for (const LogRecord& record : batch) {
    const auto rx = AsInt64(record.rx);
    auto run = [](SqliteStatement& statement) {
      statement.Step();
      statement.Reset();
    };
    std::visit(
        [&](const auto& item) {
          using T = std::decay_t<decltype(item)>;
          if constexpr (std::is_same_v<T, neurodmc::Measurement>) {
            SqliteStatement& q = s.measurement;
            q.Bind(1, rx);
            q.Bind(2, record.received_at);
            q.Bind(3, item.loop_id().to_string());
            q.Bind(4, AsInt64(item.sequence_number()));
            q.Bind(5, item.sample_time());
            q.Bind(6, EncodeVector(item.values()));
            q.Bind(7, EncodeVector(item.applied_u()));
            run(q);
          } else if constexpr (std::is_same_v<T, neurodmc::Disturbance>) {
            SqliteStatement& q = s.disturbance;
            q.Bind(1, rx);
            q.Bind(2, record.received_at);
            q.Bind(3, item.loop_id().to_string());
            q.Bind(4, AsInt64(item.sequence_number()));
            q.Bind(5, item.sample_time());
            q.Bind(6, EncodeVector(item.values()));
            run(q);
          } else if constexpr (std::is_same_v<T, neurodmc::SetPoint>) {
            SqliteStatement& q = s.set_point;
            q.Bind(1, rx);
            q.Bind(2, record.received_at);
            q.Bind(3, item.loop_id().to_string());
            q.Bind(4, item.sample_time());
            q.Bind(5, EncodeVector(item.values()));
            run(q);
          } else if constexpr (std::is_same_v<T, neurodmc::ControlAction>) {
            SqliteStatement& q = s.control_action;
            q.Bind(1, rx);
            q.Bind(2, record.received_at);
            q.Bind(3, item.loop_id().to_string());
            q.Bind(4, AsInt64(item.sequence_number()));
            q.Bind(5, item.sample_time());
            q.Bind(6, EncodeVector(item.u()));
            q.Bind(7, EncodeVector(item.u_dmc()));
            q.Bind(8, EncodeVector(item.u_network()));
            run(q);
          } else if constexpr (std::is_same_v<T, neurodmc::ControllerStatus>) {
            SqliteStatement& q = s.controller_status;
            q.Bind(1, rx);
            q.Bind(2, record.received_at);
            q.Bind(3, item.loop_id().to_string());
            q.Bind(4, AsInt64(item.sequence_number()));
            q.Bind(5, item.sample_time());
            q.Bind(6, EncodeVector(item.delta_u_model()));
            q.Bind(7, EncodeVector(item.delta_u_disturbance()));
            q.Bind(8, EncodeVector(item.disturbance_estimate()));
            q.Bind(9, EncodeVector(item.setpoint()));
            q.Bind(10, std::int64_t{item.accepted()});
            q.Bind(11, std::int64_t{item.learning()});
            q.Bind(12, std::int64_t{item.auto_mode()});
            q.Bind(13, item.training_error());
            q.Bind(14, item.compute_time_us());
            q.Bind(15, AsInt64(item.samples()));
            q.Bind(16, AsInt64(item.rejected()));
            q.Bind(17, AsInt64(item.late()));
            q.Bind(18, AsInt64(item.held()));
            q.Bind(19, AsInt64(item.overridden()));
            q.Bind(20, static_cast<std::int64_t>(item.readback() ? 1 : 0));
            q.Bind(21, static_cast<std::int64_t>(item.learning_paused() ? 1 : 0));
            q.Bind(22, AsInt64(item.rollbacks()));
            q.Bind(23, AsInt64(item.constrained()));
            q.Bind(24, AsInt64(item.qp_failures()));
            q.Bind(25, AsInt64(item.guarded()));
            q.Bind(26, static_cast<std::int64_t>(item.learning_warnings()));
            q.Bind(27, EncodeVector(FlagsAsDoubles(item.network_output_at_bound())));
            q.Bind(28, EncodeVector(item.network_output_scale()));
            q.Bind(29, EncodeVector(item.network_input_scale()));
            q.Bind(30, EncodeVector(
                           std::vector<double>(item.cv_state().begin(), item.cv_state().end())));
            q.Bind(31, AsInt64(item.bad_reads()));
            run(q);
          } else if constexpr (std::is_same_v<T, CycleRecord>) {
            SqliteStatement& q = s.cycle_ise;
            q.Bind(1, rx);
            q.Bind(2, record.received_at);
            q.Bind(3, item.loop_id);
            q.Bind(4, AsInt64(item.cycle));
            q.Bind(5, AsInt64(item.first_sequence));
            q.Bind(6, std::int64_t{item.samples});
            q.Bind(7, EncodeVector(ToStd(item.ise)));
            q.Bind(8, item.ise.sum());
            q.Bind(9, EncodeVector(ToStd(item.dud_rms)));
            run(q);
          } else {
            static_assert(std::is_same_v<T, MetaRecord>);
            s.meta.Bind(1, item.key);
            s.meta.Bind(2, item.value);
            run(s.meta);
          }
        },
        record.item);
  }
  s.commit.Step();
  s.commit.Reset();
}

}  // namespace neurodmc::monitor
