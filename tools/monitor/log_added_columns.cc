#include "tools/monitor/log_added_columns.h"

namespace neurodmc::monitor {

bool HasColumn(SqliteDb& db, const std::string& table, const std::string& column) {
  SqliteStatement q(db, "SELECT 1 FROM pragma_table_info(?) WHERE name = ?");
  q.Bind(1, table);
  q.Bind(2, column);
  return q.Step();
}

void AddVersionThreeColumns(SqliteDb& db) {
  if (!HasColumn(db, "measurement", "applied_u")) {
    db.Exec("ALTER TABLE measurement ADD COLUMN applied_u TEXT NOT NULL DEFAULT '[]'");
  }
  for (const char* column : kVersionThreeStatusColumns) {
    if (!HasColumn(db, "controller_status", column)) {
      db.Exec(std::string("ALTER TABLE controller_status ADD COLUMN ") + column +
              " INTEGER NOT NULL DEFAULT 0");
    }
  }
}

namespace {

template <std::size_t N>
void AddStatusColumns(SqliteDb& db, const AddedColumn (&columns)[N]) {
  for (const AddedColumn& column : columns) {
    if (!HasColumn(db, "controller_status", column.name)) {
      db.Exec(std::string("ALTER TABLE controller_status ADD COLUMN ") + column.name + " " +
              column.type);
    }
  }
}

template <std::size_t N>
std::string StatusColumns(SqliteDb& db, const AddedColumn (&columns)[N]) {
  std::string list;
  for (const AddedColumn& column : columns) {
    list += ", " + ColumnOr(db, "controller_status", column.name, column.absent);
  }
  return list;
}

}  // namespace

void AddVersionFourColumns(SqliteDb& db) { AddStatusColumns(db, kVersionFourStatusColumns); }
void AddVersionFiveColumns(SqliteDb& db) { AddStatusColumns(db, kVersionFiveStatusColumns); }

std::string ColumnOr(SqliteDb& db, const std::string& table, const std::string& column,
                     const std::string& absent) {
  return HasColumn(db, table, column) ? column : absent;
}

std::string VersionThreeStatusColumns(SqliteDb& db) {
  std::string columns;
  for (const char* column : kVersionThreeStatusColumns) {
    columns += ", " + ColumnOr(db, "controller_status", column, "0");
  }
  return columns;
}

std::string VersionFourStatusColumns(SqliteDb& db) {
  return StatusColumns(db, kVersionFourStatusColumns);
}
std::string VersionFiveStatusColumns(SqliteDb& db) {
  return StatusColumns(db, kVersionFiveStatusColumns);
}

}  // namespace neurodmc::monitor
