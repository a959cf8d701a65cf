#include "tools/monitor/log_runs.h"

#include <map>

#include "tools/monitor/sqlite_db.h"

namespace neurodmc::monitor {

namespace {

constexpr char kRunTable[] = R"sql(
CREATE TABLE run(id INTEGER PRIMARY KEY, first_rx INTEGER NOT NULL, started_at TEXT NOT NULL,
  finished_at TEXT, command TEXT NOT NULL, config TEXT NOT NULL);
)sql";

// The tables whose rows carry an rx (every one but meta and run).
constexpr const char* kRowTables[] = {"measurement",    "disturbance",       "set_point",
                                      "control_action", "controller_status", "cycle_ise"};

std::map<std::string, std::string> MetaRows(SqliteDb& db) {
  std::map<std::string, std::string> rows;
  SqliteStatement q(db, "SELECT key, value FROM meta");
  while (q.Step()) rows[q.ColumnText(0)] = q.ColumnText(1);
  return rows;
}

// The one run of a version-1 log, from its meta table.
LogRun RunOfVersionOne(SqliteDb& db) {
  std::map<std::string, std::string> meta = MetaRows(db);
  LogRun run;
  run.id = 1;
  run.started_at = meta["started_at"];
  run.finished_at = meta["finished_at"];
  run.config = meta["config"];
  return run;
}

}  // namespace

void EnsureRunTable(SqliteDb& db) {
  if (db.HasTable("run")) return;
  const LogRun first = RunOfVersionOne(db);
  db.Exec(kRunTable);
  if (LastRx(db) == 0 && first.started_at.empty()) return;  // a new log: no run yet
  SqliteStatement insert(db, "INSERT INTO run VALUES (1, 1, ?, ?, '', ?)");
  insert.Bind(1, first.started_at);
  insert.Bind(2, first.finished_at);
  insert.Bind(3, first.config);
  insert.Step();
}

std::vector<LogRun> ReadRuns(SqliteDb& db) {
  if (!db.HasTable("run")) return {RunOfVersionOne(db)};
  std::vector<LogRun> runs;
  SqliteStatement q(db,
                    "SELECT id, first_rx, started_at, ifnull(finished_at, ''), command, config "
                    "FROM run ORDER BY id");
  while (q.Step()) {
    LogRun run;
    run.id = static_cast<int>(q.ColumnInt(0));
    run.first_rx = static_cast<std::uint64_t>(q.ColumnInt(1));
    run.started_at = q.ColumnText(2);
    run.finished_at = q.ColumnText(3);
    run.command = q.ColumnText(4);
    run.config = q.ColumnText(5);
    runs.push_back(std::move(run));
  }
  return runs;
}

LogRun BeginRun(SqliteDb& db, const std::string& started_at, const std::string& command,
                const std::string& config) {
  LogRun run;
  const std::vector<LogRun> earlier = ReadRuns(db);
  run.id = earlier.empty() ? 1 : earlier.back().id + 1;
  run.first_rx = LastRx(db) + 1;
  run.started_at = started_at;
  run.command = command;
  run.config = config;
  SqliteStatement insert(db, "INSERT INTO run VALUES (?, ?, ?, NULL, ?, ?)");
  insert.Bind(1, static_cast<std::int64_t>(run.id));
  insert.Bind(2, static_cast<std::int64_t>(run.first_rx));
  insert.Bind(3, started_at);
  insert.Bind(4, command);
  insert.Bind(5, config);
  insert.Step();
  return run;
}

void EndRun(SqliteDb& db, int id, const std::string& finished_at) {
  SqliteStatement update(db, "UPDATE run SET finished_at = ? WHERE id = ?");
  update.Bind(1, finished_at);
  update.Bind(2, static_cast<std::int64_t>(id));
  update.Step();
}

std::uint64_t LastRx(SqliteDb& db) {
  std::string sql = "SELECT max(0";
  for (const char* table : kRowTables)
    sql += std::string(", (SELECT ifnull(max(rx), 0) FROM ") + table + ")";
  sql += ")";
  return std::stoull(db.QueryText(sql));
}

}  // namespace neurodmc::monitor
