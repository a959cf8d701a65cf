#pragma once

#include <string>

#include "tools/monitor/sqlite_db.h"

namespace neurodmc::monitor {

/// Schema version 3 added the readback to a log: measurement.applied_u (a JSON list; `[]`:
/// not known) and controller_status.held, .overridden, .readback. Logs of versions 1 and 2
/// lack them; these keep one reader and one writer for all three.

/// Whether @p table has a column @p column.
bool HasColumn(SqliteDb& db, const std::string& table, const std::string& column);

/// Adds the version-3 columns to an older log that is being appended to (with their
/// defaults, which say "not known" for the rows already there). Idempotent.
void AddReadbackColumns(SqliteDb& db);

/// The SELECT expression for @p column of @p table: the column, or @p absent (an SQL
/// literal) in a log that predates it.
std::string ColumnOr(SqliteDb& db, const std::string& table, const std::string& column,
                     const std::string& absent);

}  // namespace neurodmc::monitor
