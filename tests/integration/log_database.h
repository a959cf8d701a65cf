#pragma once

#include <sqlite3.h>

#include <string>
#include <vector>

namespace neurodmc::testing {

// A read-only look at the monitor's database while (or after) it is written.
class LogDatabase {
 public:
  explicit LogDatabase(const std::string& path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      sqlite3_close(db_);
      db_ = nullptr;
    }
  }
  ~LogDatabase() { sqlite3_close(db_); }
  bool ok() const { return db_ != nullptr; }

  // The first column of each row of a query, as text ("" on an error).
  std::vector<std::string> Column(const std::string& sql) const {
    std::vector<std::string> values;
    sqlite3_stmt* statement = nullptr;
    if (!db_ || sqlite3_prepare_v2(db_, sql.c_str(), -1, &statement, nullptr) != SQLITE_OK) {
      return values;
    }
    while (sqlite3_step(statement) == SQLITE_ROW) {
      const unsigned char* text = sqlite3_column_text(statement, 0);
      values.emplace_back(text ? reinterpret_cast<const char*>(text) : "");
    }
    sqlite3_finalize(statement);
    return values;
  }
  long Number(const std::string& sql) const {
    const auto values = Column(sql);
    return values.empty() || values[0].empty() ? -1 : std::stol(values[0]);
  }

 private:
  sqlite3* db_ = nullptr;
};

}  // namespace neurodmc::testing
