#pragma once

#include <map>
#include <string>

#include "tools/metrics/csv_file.h"
#include "tools/monitor/loop_shape.h"

namespace neurodmc::monitor {

/// What a sample log says about itself (its meta table), so that it can be exported
/// later without the scenario.
struct LogMeta {
  int domain = 0;
  std::string loop_id;     ///< the loop recorded; empty with all_loops
  bool all_loops = false;  ///< every loop id of the domain was recorded
  LoopShape shape;
  metrics::SignalNames names;
  /// Each signal's unit from the plant file, in the order of `names` (for the plots' axes);
  /// empty lists in a log written before units were recorded.
  metrics::SignalNames units;
  std::string time_unit;
  std::string config;      ///< the scenario file, as given
  std::string started_at;  ///< ISO 8601, UTC

  /// The meta table's rows (key → text).
  std::map<std::string, std::string> ToRows() const;
  /// @throws std::runtime_error naming the missing or bad key.
  static LogMeta FromRows(const std::map<std::string, std::string>& rows);
};

/// The version of the schema that SampleLog writes (meta key "schema_version").
// 2: the run table (log_runs.h); 3: the readback columns; 4: the learning watch's and the
// learner's scales (log_added_columns.h).
inline constexpr int kSampleLogSchemaVersion = 5;

/// Now, as ISO 8601 UTC with milliseconds ("2024-05-01T12:00:00.123Z").
std::string NowIso8601();

}  // namespace neurodmc::monitor
