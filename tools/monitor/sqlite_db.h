#pragma once

#include <cstdint>
#include <string>

struct sqlite3;
struct sqlite3_stmt;

namespace neurodmc::monitor {

/// An SQLite connection (RAII). Every failure throws std::runtime_error with the file and
/// SQLite's own message. A connection is used by one thread at a time.
class SqliteDb {
 public:
  enum class Mode {
    kCreate,     ///< read-write, created if missing
    kReadWrite,  ///< read-write, must exist (recovers a WAL left by a killed writer)
    kReadOnly,   ///< read-only, must exist
  };
  SqliteDb(const std::string& path, Mode mode);
  ~SqliteDb();
  SqliteDb(const SqliteDb&) = delete;
  SqliteDb& operator=(const SqliteDb&) = delete;

  /// Runs one or more statements that return no rows we need.
  void Exec(const std::string& sql);
  /// The first column of the first row of @p sql as text ("" when there is no row).
  std::string QueryText(const std::string& sql);
  /// Whether a table of that name exists.
  bool HasTable(const std::string& name);

  sqlite3* native() const { return db_; }
  const std::string& path() const { return path_; }
  /// "<path>: <what>: <SQLite's message>".
  [[noreturn]] void Fail(const std::string& what) const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

/// A prepared statement (RAII), reused with Reset().
class SqliteStatement {
 public:
  SqliteStatement(SqliteDb& db, const std::string& sql);
  ~SqliteStatement();
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;

  // Parameters count from 1, as in SQLite.
  void Bind(int index, double value);
  void Bind(int index, std::int64_t value);
  void Bind(int index, const std::string& text);
  /// true: a row is ready to read; false: the statement is done.
  bool Step();
  /// Ready for new bindings.
  void Reset();

  // Columns count from 0, as in SQLite.
  double ColumnDouble(int column) const;
  std::int64_t ColumnInt(int column) const;
  std::string ColumnText(int column) const;
  bool ColumnIsNull(int column) const;

 private:
  SqliteDb& db_;
  sqlite3_stmt* statement_ = nullptr;
};

}  // namespace neurodmc::monitor
