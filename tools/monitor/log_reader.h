#pragma once

#include <map>
#include <string>
#include <vector>

#include "tools/monitor/log_meta.h"
#include "tools/monitor/log_record.h"
#include "tools/monitor/log_runs.h"

namespace neurodmc::monitor {

/// A sample log read back: its meta rows and every record, in arrival order (rx).
struct SampleLogContents {
  std::map<std::string, std::string> meta_rows;  ///< the latest run's
  std::vector<LogRun> runs;                      ///< every run of the log
  LogRun run;                                    ///< the one whose records these are
  LogMeta meta;
  std::vector<LogRecord> records;
  /// The loop ids that have any record, sorted.
  std::vector<std::string> LoopIds() const;
};

/// Reads a database that SampleLog wrote, also one whose writer was killed (SQLite
/// recovers the WAL) or is still writing (a consistent snapshot). REALs stored as NULL
/// (SQLite's NaN) read back as NaN.
/// @param loop_id only this loop's records, when not empty.
/// @param run only this run's records (log_runs.h); 0: the last run.
/// @throws std::runtime_error when the file is missing, is not a sample log, or is of
///         another schema version, or has no such run.
SampleLogContents ReadSampleLog(const std::string& path, const std::string& loop_id = {},
                                int run = 0);

}  // namespace neurodmc::monitor
