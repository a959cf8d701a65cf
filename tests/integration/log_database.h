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
  // The measurements the log holds for run @p run (a monitor's start; -1 while that run does
  // not exist yet).
  long MeasurementsOfRun(int run) const {
    const std::string id = std::to_string(run), next_id = std::to_string(run + 1);
    const std::string first = "(SELECT first_rx FROM run WHERE id = " + id + ")";
    const std::string next = "(SELECT first_rx FROM run WHERE id = " + next_id + ")";
    if (Number("SELECT COUNT(*) FROM run WHERE id = " + id) != 1) return -1;
    return Number("SELECT COUNT(*) FROM measurement WHERE rx >= " + first + " AND (rx < " + next +
                  " OR " + next + " IS NULL)");
  }

 private:
  sqlite3* db_ = nullptr;
};

}  // namespace neurodmc::testing
