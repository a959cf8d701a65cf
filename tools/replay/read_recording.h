#pragma once

#include <string>

#include "tools/replay/recording.h"

namespace neurodmc::replay {

/// Reads a recording of either kind, told apart by the file's first bytes: an SQLite
/// database is a neurodmc-monitor sample log (ReadLogRecording, of @p loop_id), anything
/// else a CSV (ReadCsvRecording; @p loop_id must be empty, a CSV has one loop).
/// @throws RecordingError as those do, or when the file is missing or a CSV is given a loop.
Recording ReadRecording(const std::string& path, const std::string& loop_id = {});

/// Whether the file starts with SQLite's header ("SQLite format 3\0").
bool IsSqliteFile(const std::string& path);

}  // namespace neurodmc::replay
