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

/// Schema version 4 added the learning watch's columns to controller_status:
/// learning_warnings (the bit set) and network_output_at_bound (a JSON list of 0 and 1), and
/// the learner's network_output_scale and network_input_scale (JSON lists). In an older log
/// they read as no warning and empty lists (not known).
struct AddedColumn {
  const char* name;
  const char* type;    ///< its SQL type and default
  const char* absent;  ///< an SQL literal read in a log that predates it
};
inline constexpr AddedColumn kVersionFourStatusColumns[] = {
    {"learning_warnings", "INTEGER NOT NULL DEFAULT 0", "0"},
    {"network_output_at_bound", "TEXT NOT NULL DEFAULT '[]'", "'[]'"},
    {"network_output_scale", "TEXT NOT NULL DEFAULT '[]'", "'[]'"},
    {"network_input_scale", "TEXT NOT NULL DEFAULT '[]'", "'[]'"}};

/// Schema version 5 added the bad CV readings' columns to controller_status: cv_state (a
/// JSON list, one CvState code per CV) and bad_reads. In an older log they read as not known
/// (an empty list) and 0.
inline constexpr AddedColumn kVersionFiveStatusColumns[] = {
    {"cv_state", "TEXT NOT NULL DEFAULT '[]'", "'[]'"},
    {"bad_reads", "INTEGER NOT NULL DEFAULT 0", "0"}};

/// Whether @p table has a column @p column.
bool HasColumn(SqliteDb& db, const std::string& table, const std::string& column);

/// Adds the version-3 columns to an older log that is being appended to (with their
/// defaults, which say "not known" for the rows already there). Idempotent.
void AddVersionThreeColumns(SqliteDb& db);
/// The same for the version-4 and version-5 columns. Idempotent.
void AddVersionFourColumns(SqliteDb& db);
void AddVersionFiveColumns(SqliteDb& db);

/// The SELECT expression for @p column of @p table: the column, or @p absent (an SQL
/// literal) in a log that predates it.
std::string ColumnOr(SqliteDb& db, const std::string& table, const std::string& column,
                     const std::string& absent);

/// ", held, overridden, ..." for a SELECT of controller_status: each version-3 column, or 0
/// in a log that predates it.
std::string VersionThreeStatusColumns(SqliteDb& db);
/// The same for the version-4 columns (kVersionFourStatusColumns' `absent` where missing),
/// and the version-5 ones.
std::string VersionFourStatusColumns(SqliteDb& db);
std::string VersionFiveStatusColumns(SqliteDb& db);

}  // namespace neurodmc::monitor
