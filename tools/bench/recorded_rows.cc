#include "tools/bench/recorded_rows.h"

#include "tools/monitor/sqlite_db.h"

namespace neurodmc::bench {

std::map<std::string, std::uint64_t> DistinctSamplesPerTable(const std::string& db_path) {
  monitor::SqliteDb db(db_path, monitor::SqliteDb::Mode::kReadOnly);
  std::map<std::string, std::uint64_t> counts;
  for (const char* table : {"measurement", "disturbance", "control_action", "controller_status"}) {
    monitor::SqliteStatement count(
        db, std::string("SELECT COUNT(*) FROM (SELECT DISTINCT loop_id, seq FROM ") + table + ")");
    counts[table] = count.Step() ? static_cast<std::uint64_t>(count.ColumnInt(0)) : 0;
  }
  return counts;
}

}  // namespace neurodmc::bench
