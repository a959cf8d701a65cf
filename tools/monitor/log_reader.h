#pragma once

#include <cstdint>
#include <map>
#include <optional>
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

/// A stretch of one loop's samples: sequence numbers from..to.
struct SeqWindow {
  std::uint64_t from = 0;
  std::uint64_t to = 0;
};

/// Reads a database that SampleLog wrote, also one whose writer was killed (SQLite
/// recovers the WAL) or is still writing (a consistent snapshot). REALs stored as NULL
/// (SQLite's NaN) read back as NaN.
/// @param loop_id only this loop's records, when not empty.
/// @param run only this run's records (log_runs.h); 0: the last run.
/// @param window with @p loop_id: only the records that arrived from the measurement of
///        sample from − 64 up to the status of sample to + 65, found by the (loop_id, seq)
///        indexes, so that reading a page of a long log costs the page, not the log. The
///        margin holds every topic of the samples from..to (each topic arrives in order, and
///        a sample's topics within a few samples of each other); the records outside
///        from..to that come with them are the caller's to skip.
/// @throws std::runtime_error when the file is missing, is not a sample log, or is of
///         another schema version, or has no such run.
SampleLogContents ReadSampleLog(const std::string& path, const std::string& loop_id = {},
                                int run = 0, std::optional<SeqWindow> window = std::nullopt);

}  // namespace neurodmc::monitor
