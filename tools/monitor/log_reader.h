#pragma once

#include <map>
#include <string>
#include <vector>

#include "tools/monitor/log_meta.h"
#include "tools/monitor/log_record.h"

namespace neurodmc::monitor {

/// A sample log read back: its meta rows and every record, in arrival order (rx).
struct SampleLogContents {
  std::map<std::string, std::string> meta_rows;
  LogMeta meta;
  std::vector<LogRecord> records;
  /// The loop ids that have any record, sorted.
  std::vector<std::string> LoopIds() const;
};

/// Reads a database that SampleLog wrote, also one whose writer was killed (SQLite
/// recovers the WAL) or is still writing (a consistent snapshot). REALs stored as NULL
/// (SQLite's NaN) read back as NaN.
/// @param loop_id only this loop's records, when not empty.
/// @throws std::runtime_error when the file is missing, is not a sample log, or is of
///         another schema version.
SampleLogContents ReadSampleLog(const std::string& path, const std::string& loop_id = {});

}  // namespace neurodmc::monitor
