#pragma once

#include <string>

#include "tools/monitor/sqlite_db.h"

namespace neurodmc::monitor {

/// Schema version 3 added columns to a log: measurement.applied_u (the readback, a JSON list;
/// `[]`: not known) and, in controller_status, the readback's, the supervisor's and the
/// limits' (kVersionThreeStatusColumns). Logs of versions 1 and 2 lack them; these keep one
/// reader and one writer for all three.

/// The integer columns of controller_status that version 3 added, in their order.
inline constexpr const char* kVersionThreeStatusColumns[] = {
    "held",      "overridden",  "readback",    "learning_paused",
    "rollbacks", "constrained", "qp_failures", "guarded"};

/// Whether @p table has a column @p column.
bool HasColumn(SqliteDb& db, const std::string& table, const std::string& column);

/// Adds the version-3 columns to an older log that is being appended to (with their
/// defaults, which say "not known" for the rows already there). Idempotent.
void AddVersionThreeColumns(SqliteDb& db);

/// The SELECT expression for @p column of @p table: the column, or @p absent (an SQL
/// literal) in a log that predates it.
std::string ColumnOr(SqliteDb& db, const std::string& table, const std::string& column,
                     const std::string& absent);

/// ", held, overridden, ..." for a SELECT of controller_status: each version-3 column, or 0
/// in a log that predates it.
std::string VersionThreeStatusColumns(SqliteDb& db);

}  // namespace neurodmc::monitor
