#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace neurodmc::monitor {

class SqliteDb;

/// One recording run of a sample log: a monitor that opened it, from its start to its close.
/// A log holds its runs one after another; run k is the rows with first_rx(k) ≤ rx <
/// first_rx(k + 1) (rx is the arrival order across all tables, and never restarts).
struct LogRun {
  int id = 0;                  ///< 1, 2, …
  std::uint64_t first_rx = 1;  ///< its first row
  std::string started_at;      ///< ISO 8601, UTC
  std::string finished_at;     ///< empty: the monitor did not close it (killed, crashed)
  std::string command;         ///< the monitor's command line
  std::string config;          ///< its scenario file, as given
};

/// The run table, schema version 2:
///   run(id INTEGER PRIMARY KEY, first_rx INTEGER, started_at TEXT, finished_at TEXT,
///       command TEXT, config TEXT)
/// Creates it when missing. A version-1 log (which has none) gets the run it holds: run 1
/// from rx 1, with the meta table's started_at, finished_at and config.
void EnsureRunTable(SqliteDb& db);

/// Every run, in order. A version-1 log without a run table reads as that one run.
std::vector<LogRun> ReadRuns(SqliteDb& db);

/// Adds a run that starts after every row the log holds; returns it (its id and first_rx).
LogRun BeginRun(SqliteDb& db, const std::string& started_at, const std::string& command,
                const std::string& config);

/// Marks run @p id as closed cleanly at @p finished_at.
void EndRun(SqliteDb& db, int id, const std::string& finished_at);

/// The largest rx of any table (0 for an empty log).
std::uint64_t LastRx(SqliteDb& db);

}  // namespace neurodmc::monitor
