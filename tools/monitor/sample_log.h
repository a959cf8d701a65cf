#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "tools/monitor/log_meta.h"
#include "tools/monitor/log_record.h"
#include "tools/monitor/log_runs.h"

namespace neurodmc::monitor {

class SqliteDb;

/// How a monitor opens its log.
struct RecordingRun {
  std::string command;            ///< its command line, for the run table
  bool replace_existing = false;  ///< --overwrite: a new file instead of a new run
};

/// Records samples to an SQLite database in WAL mode, on a writer thread of its own, so that
/// the DDS listener threads that call Append never wait for the disk.
///
/// Durability: the writer takes everything queued so far and commits it in one transaction,
/// then waits for more; at the rates of a control loop each transaction holds one sample or a
/// few. With journal_mode=WAL and synchronous=NORMAL a commit is in the WAL file (the OS
/// page cache) when it returns, so a kill -9 of the process loses nothing committed, only
/// what was still queued (a power cut may lose the last commits; the file stays consistent).
/// Other connections may read the database at any time, also while it is written.
///
/// Schema (one table per topic; rx, the arrival order across all tables, is the rowid; seq
/// is sequence_number, t is sample_time in the plant's time unit; received_at is Unix
/// seconds; a vector is a JSON array text whose numbers read back bit for bit, NaN as null
/// and ±∞ as ±1e999, see EncodeVector; uint64 values are stored as int64, two's complement):
///   meta(key TEXT PRIMARY KEY, value TEXT)                      see LogMeta::ToRows
///   run(id, first_rx, started_at, finished_at, command, config)  see log_runs.h
///   measurement(rx, received_at, loop_id, seq, t, y)
///   disturbance(rx, received_at, loop_id, seq, t, d)
///   set_point(rx, received_at, loop_id, t, r)
///   control_action(rx, received_at, loop_id, seq, t, u, u_dmc, u_network)
///   controller_status(rx, received_at, loop_id, seq, t, delta_u_model, delta_u_disturbance,
///       disturbance_estimate, setpoint, accepted, learning, auto_mode, training_error,
///       compute_time_us, samples, rejected, late)
///   cycle_ise(rx, received_at, loop_id, cycle, first_seq, samples, ise, ise_total, dud_rms)
/// with an index on (loop_id, seq) (cycle_ise: (loop_id, cycle)) of every table.
class SampleLog {
 public:
  /// Opens the database at @p path for a new run (see log_runs.h) and starts the writer.
  /// An existing log of the same recording (loop id, signal counts, sample time and time
  /// unit) is appended to: its rows stay and this run's come after them. A new file, or
  /// with @p recording.replace_existing a fresh one in place of the old (and of its -wal
  /// and -shm files), gets the schema. @p meta is written to the meta table (it describes
  /// the latest run). Holds an advisory lock on "<path>.lock" while it is open, and removes
  /// that file at Close, so that two monitors never record into one file.
  /// @throws std::runtime_error when the file is locked by another monitor, is not a sample
  ///         log, holds another recording, or SQLite cannot create it or switch it to WAL.
  SampleLog(const std::string& path, const LogMeta& meta, const RecordingRun& recording = {});
  /// Close().
  ~SampleLog();
  SampleLog(const SampleLog&) = delete;
  SampleLog& operator=(const SampleLog&) = delete;

  /// Queues @p item and returns its rx. Thread-safe; takes only the queue's mutex (never
  /// waits for the disk). Items appended after Close() are dropped (rx 0).
  std::uint64_t Append(LogItem item);

  /// Waits until everything appended before this call is committed, at most @p timeout.
  /// Returns false on timeout or when a write failed (see error()).
  [[nodiscard]] bool Flush(std::chrono::nanoseconds timeout);

  /// Commits everything queued, writes the meta row finished_at, stops the writer and closes
  /// the database. Idempotent.
  void Close();

  std::uint64_t appended() const;
  /// Items the writer has handled (committed, or lost to a write error).
  std::uint64_t written() const;
  /// The first write error, or "" while every write succeeded.
  std::string error() const;
  const std::string& path() const { return path_; }
  /// This monitor's run: its id and first rx.
  const LogRun& run() const { return run_; }

 private:
  /// Throws unless the existing log at path_ can take a run recorded with @p meta.
  void CheckAppendable(SqliteDb& db, const LogMeta& meta) const;
  void WriterLoop();
  void WriteBatch(const std::vector<LogRecord>& batch);

  std::string path_;
  std::string lock_path_;
  int lock_fd_ = -1;
  LogRun run_;
  std::unique_ptr<SqliteDb> db_;
  struct Statements;
  std::unique_ptr<Statements> statements_;

  mutable std::mutex mutex_;
  std::condition_variable queued_;   // the writer waits for work
  std::condition_variable written_;  // Flush waits for the writer
  std::vector<LogRecord> queue_;
  std::uint64_t appended_ = 0;
  std::uint64_t written_count_ = 0;
  bool stopping_ = false;
  bool closed_ = false;
  std::string error_;
  std::thread writer_;
};

}  // namespace neurodmc::monitor
