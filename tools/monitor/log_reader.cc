#include "tools/monitor/log_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "tools/monitor/log_added_columns.h"
#include "tools/monitor/log_runs.h"
#include "tools/monitor/sqlite_db.h"
#include "tools/monitor/vector_text.h"

namespace neurodmc::monitor {

namespace {

// SQLite stores a NaN REAL as NULL.
double RealOrNan(const SqliteStatement& q, int column) {
  return q.ColumnIsNull(column) ? std::nan("") : q.ColumnDouble(column);
}

std::uint64_t AsUint64(std::int64_t value) { return static_cast<std::uint64_t>(value); }

Eigen::VectorXd ToEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

const std::string& LoopIdOf(const LogItem& item, std::string& scratch) {
  return std::visit(
      [&](const auto& x) -> const std::string& {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, CycleRecord>) {
          return x.loop_id;
        } else if constexpr (std::is_same_v<T, MetaRecord>) {
          scratch.clear();
          return scratch;
        } else {
          scratch = x.loop_id().to_string();
          return scratch;
        }
      },
      item);
}

// The rows of one run: first ≤ rx < end (end 0: no end).
struct RxRange {
  std::uint64_t first = 1;
  std::uint64_t end = 0;
};

// Runs "SELECT ... FROM table WHERE rx in range [AND loop_id = ?]" and hands each row to read.
template <class Read>
void ReadTable(const std::string& path, SqliteDb& db, const std::string& columns,
               const std::string& table, const std::string& loop_id, RxRange range,
               std::vector<LogRecord>* out, Read&& read) {
  SqliteStatement q(db, "SELECT rx, received_at, " + columns + " FROM " + table +
                            " WHERE rx >= ? AND (? = 0 OR rx < ?)" +
                            (loop_id.empty() ? "" : " AND loop_id = ?"));
  q.Bind(1, static_cast<std::int64_t>(range.first));
  q.Bind(2, static_cast<std::int64_t>(range.end));
  q.Bind(3, static_cast<std::int64_t>(range.end));
  if (!loop_id.empty()) q.Bind(4, loop_id);
  while (q.Step()) {
    LogRecord record;
    record.rx = AsUint64(q.ColumnInt(0));
    record.received_at = q.ColumnDouble(1);
    try {
      record.item = read(q);
    } catch (const std::invalid_argument& e) {
      // A damaged cell (DecodeVector): the reader's one kind of error, with its place.
      throw std::runtime_error(path + ": table " + table + ", row rx " + std::to_string(record.rx) +
                               ": " + e.what());
    }
    out->push_back(std::move(record));
  }
}

}  // namespace

std::vector<std::string> SampleLogContents::LoopIds() const {
  std::set<std::string> ids;
  std::string scratch;
  for (const LogRecord& record : records) {
    if (std::holds_alternative<MetaRecord>(record.item)) continue;
    ids.insert(LoopIdOf(record.item, scratch));
  }
  return {ids.begin(), ids.end()};
}

// The rx of the first row of @p table for @p loop_id in @p range whose seq is at least (or,
// with @p after, above) @p seq, in seq order; nothing when there is none.
std::optional<std::uint64_t> FirstRxFromSeq(SqliteDb& db, const std::string& table,
                                            const std::string& loop_id, RxRange range,
                                            std::uint64_t seq) {
  SqliteStatement q(db, "SELECT rx FROM " + table +
                            " WHERE loop_id = ? AND seq >= ? AND rx >= ? AND (? = 0 OR rx < ?)"
                            " ORDER BY seq LIMIT 1");
  q.Bind(1, loop_id);
  q.Bind(2, static_cast<std::int64_t>(seq));
  q.Bind(3, static_cast<std::int64_t>(range.first));
  q.Bind(4, static_cast<std::int64_t>(range.end));
  q.Bind(5, static_cast<std::int64_t>(range.end));
  if (!q.Step()) return std::nullopt;
  return AsUint64(q.ColumnInt(0));
}

// The part of @p range that holds every topic of samples window.from..window.to of loop_id.
RxRange Narrowed(SqliteDb& db, const std::string& loop_id, RxRange range, SeqWindow window) {
  constexpr std::uint64_t kMargin = 64;
  const auto first = FirstRxFromSeq(db, "measurement", loop_id, range,
                                    window.from - std::min(window.from, kMargin));
  if (!first) return {std::numeric_limits<std::int64_t>::max(), 0};  // nothing from there on
  RxRange narrowed{*first, range.end};
  if (const auto end =
          FirstRxFromSeq(db, "controller_status", loop_id, range, window.to + kMargin + 1)) {
    narrowed.end = *end;
  }
  return narrowed;
}

SampleLogContents ReadSampleLog(const std::string& path, const std::string& loop_id, int run,
                                std::optional<SeqWindow> window) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file");
  // Read-write, so that SQLite can recover the WAL of a writer that was killed; read-only
  // when the file is not ours to write.
  std::unique_ptr<SqliteDb> db;
  try {
    db = std::make_unique<SqliteDb>(path, SqliteDb::Mode::kReadWrite);
  } catch (const std::runtime_error&) {
    db = std::make_unique<SqliteDb>(path, SqliteDb::Mode::kReadOnly);
  }
  if (!db->HasTable("meta") || !db->HasTable("measurement")) {
    throw std::runtime_error(path + ": not a neurodmc-monitor sample log");
  }
  SampleLogContents contents;
  // One read transaction: a consistent snapshot even while a monitor is writing.
  db->Exec("BEGIN");
  {
    SqliteStatement q(*db, "SELECT key, value FROM meta");
    while (q.Step()) contents.meta_rows[q.ColumnText(0)] = q.ColumnText(1);
  }
  try {
    contents.meta = LogMeta::FromRows(contents.meta_rows);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  contents.runs = ReadRuns(*db);
  if (contents.runs.empty()) throw std::runtime_error(path + ": the log holds no run");
  if (run < 0 || run > static_cast<int>(contents.runs.size())) {
    throw std::runtime_error(path + ": no run " + std::to_string(run) + " (it holds runs 1 to " +
                             std::to_string(contents.runs.size()) + ")");
  }
  const std::size_t index = run == 0 ? contents.runs.size() - 1 : static_cast<std::size_t>(run - 1);
  contents.run = contents.runs[index];
  RxRange range{contents.run.first_rx,
                index + 1 < contents.runs.size() ? contents.runs[index + 1].first_rx : 0};
  if (window && !loop_id.empty()) range = Narrowed(*db, loop_id, range, *window);
  auto& out = contents.records;
  ReadTable(path, *db, "loop_id, seq, t, y, " + ColumnOr(*db, "measurement", "applied_u", "'[]'"),
            "measurement", loop_id, range, &out, [](const SqliteStatement& q) {
              neurodmc::Measurement m;
              m.loop_id(q.ColumnText(2));
              m.sequence_number(AsUint64(q.ColumnInt(3)));
              m.sample_time(RealOrNan(q, 4));
              m.values(DecodeVector(q.ColumnText(5)));
              m.applied_u(DecodeVector(q.ColumnText(6)));
              return LogItem{std::move(m)};
            });
  ReadTable(path, *db, "loop_id, seq, t, d", "disturbance", loop_id, range, &out,
            [](const SqliteStatement& q) {
              neurodmc::Disturbance d;
              d.loop_id(q.ColumnText(2));
              d.sequence_number(AsUint64(q.ColumnInt(3)));
              d.sample_time(RealOrNan(q, 4));
              d.values(DecodeVector(q.ColumnText(5)));
              return LogItem{std::move(d)};
            });
  ReadTable(path, *db, "loop_id, t, r", "set_point", loop_id, range, &out,
            [](const SqliteStatement& q) {
              neurodmc::SetPoint p;
              p.loop_id(q.ColumnText(2));
              p.sample_time(RealOrNan(q, 3));
              p.values(DecodeVector(q.ColumnText(4)));
              return LogItem{std::move(p)};
            });
  ReadTable(path, *db, "loop_id, seq, t, u, u_dmc, u_network", "control_action", loop_id, range,
            &out, [](const SqliteStatement& q) {
              neurodmc::ControlAction c;
              c.loop_id(q.ColumnText(2));
              c.sequence_number(AsUint64(q.ColumnInt(3)));
              c.sample_time(RealOrNan(q, 4));
              c.u(DecodeVector(q.ColumnText(5)));
              c.u_dmc(DecodeVector(q.ColumnText(6)));
              c.u_network(DecodeVector(q.ColumnText(7)));
              return LogItem{std::move(c)};
            });
  ReadTable(path, *db,
            "loop_id, seq, t, delta_u_model, delta_u_disturbance, disturbance_estimate, setpoint, "
            "accepted, learning, auto_mode, training_error, compute_time_us, samples, rejected, "
            "late" +
                VersionThreeStatusColumns(*db) + VersionFourStatusColumns(*db) +
                VersionFiveStatusColumns(*db),
            "controller_status", loop_id, range, &out, [](const SqliteStatement& q) {
              neurodmc::ControllerStatus s;
              s.loop_id(q.ColumnText(2));
              s.sequence_number(AsUint64(q.ColumnInt(3)));
              s.sample_time(RealOrNan(q, 4));
              s.delta_u_model(DecodeVector(q.ColumnText(5)));
              s.delta_u_disturbance(DecodeVector(q.ColumnText(6)));
              s.disturbance_estimate(DecodeVector(q.ColumnText(7)));
              s.setpoint(DecodeVector(q.ColumnText(8)));
              s.accepted(q.ColumnInt(9) != 0);
              s.learning(q.ColumnInt(10) != 0);
              s.auto_mode(q.ColumnInt(11) != 0);
              s.training_error(RealOrNan(q, 12));
              s.compute_time_us(RealOrNan(q, 13));
              s.samples(AsUint64(q.ColumnInt(14)));
              s.rejected(AsUint64(q.ColumnInt(15)));
              s.late(AsUint64(q.ColumnInt(16)));
              s.held(AsUint64(q.ColumnInt(17)));
              s.overridden(AsUint64(q.ColumnInt(18)));
              s.readback(q.ColumnInt(19) != 0);
              s.learning_paused(q.ColumnInt(20) != 0);
              s.rollbacks(AsUint64(q.ColumnInt(21)));
              s.constrained(AsUint64(q.ColumnInt(22)));
              s.qp_failures(AsUint64(q.ColumnInt(23)));
              s.guarded(AsUint64(q.ColumnInt(24)));
              s.learning_warnings(static_cast<std::uint32_t>(q.ColumnInt(25)));
              const std::vector<double> at_bound = DecodeVector(q.ColumnText(26));
              s.network_output_at_bound(std::vector<bool>(at_bound.size()));
              for (std::size_t j = 0; j < at_bound.size(); ++j) {
                s.network_output_at_bound()[j] = at_bound[j] != 0.0;
              }
              s.network_output_scale(DecodeVector(q.ColumnText(27)));
              s.network_input_scale(DecodeVector(q.ColumnText(28)));
              const std::vector<double> cv_state = DecodeVector(q.ColumnText(29));
              s.cv_state().resize(cv_state.size());
              for (std::size_t i = 0; i < cv_state.size(); ++i) {
                // A code that is no state (a log edited by hand) reads as a reserved one.
                const double code = cv_state[i];
                s.cv_state()[i] = code >= 0.0 && code <= 255.0 ? static_cast<std::uint8_t>(code)
                                                               : std::uint8_t{255};
              }
              s.bad_reads(AsUint64(q.ColumnInt(30)));
              return LogItem{std::move(s)};
            });
  ReadTable(path, *db, "loop_id, cycle, first_seq, samples, ise, dud_rms", "cycle_ise", loop_id,
            range, &out, [](const SqliteStatement& q) {
              CycleRecord c;
              c.loop_id = q.ColumnText(2);
              c.cycle = AsUint64(q.ColumnInt(3));
              c.first_sequence = AsUint64(q.ColumnInt(4));
              c.samples = static_cast<int>(q.ColumnInt(5));
              c.ise = ToEigen(DecodeVector(q.ColumnText(6)));
              c.dud_rms = ToEigen(DecodeVector(q.ColumnText(7)));
              return LogItem{std::move(c)};
            });
  db->Exec("COMMIT");
  std::sort(out.begin(), out.end(),
            [](const LogRecord& a, const LogRecord& b) { return a.rx < b.rx; });
  return contents;
}

}  // namespace neurodmc::monitor
