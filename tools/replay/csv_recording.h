#pragma once

#include <string>

#include "tools/replay/recording.h"

namespace neurodmc::replay {

/// Reads a CSV recording: a header line and one row per sample, comma-separated, numbers
/// as C text (the trace.csv that `neurodmc-monitor --export` writes is one). Columns, found
/// by their header, in any order; others are ignored:
///   seq        the sequence number (required; rows are replayed in its order)
///   time       the sample time in the plant's time unit (required)
///   y:NAME     one per CV, the measurement (required; a row with any of them empty is
///              skipped, and counted: its measurement was not recorded)
///   d:NAME     one per disturbance (optional; all empty: no disturbance for that row)
///   r:NAME     one per CV, the set point (optional; published whenever it changes)
///   u:NAME     one per MV, the recorded control to compare with (optional)
/// A CSV does not say its loop id or time unit.
/// @throws RecordingError naming the file, the line and the reason: a missing file or
///         column, a bad number, a repeated sequence number, no row with a measurement.
Recording ReadCsvRecording(const std::string& path);

}  // namespace neurodmc::replay
