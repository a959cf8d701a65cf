#pragma once

#include <memory>
#include <string>
#include <thread>

#include "tools/monitor/hmi/hmi_json.h"
#include "tools/monitor/hmi/live_feed.h"
#include "tools/monitor/hmi/operator_action.h"
#include "tools/monitor/log_meta.h"
#include "tools/monitor/monitor.h"

namespace httplib {
class Server;
}

namespace neurodmc::monitor::hmi {

/// Where and how the page is served.
struct HmiSettings {
  std::string host = "127.0.0.1";
  int port = 0;       ///< 0: a free port (see HmiServer::port)
  std::string token;  ///< what a write must carry (Authorization: Bearer <token>)
  std::string db;     ///< the sample log, read for the history
  /// A DMC-alone run's summary.json, for the ISE plot's reference line (empty: none).
  std::string dmc_alone_summary;
  /// Where Debian's libjs-dygraphs put dygraph.min.js and dygraph.min.css.
  std::string dygraphs_dir;
  /// The scenario's MV and CV limits, drawn on the trends (LoopMetaJson).
  SignalLimits limits;
};

/// The operator's web page, served from the monitor's own data:
///   GET  /                 the loops, with their status      GET /loop?id=ID  a loop's page
///   GET  /api/loops        every loop's status (StatusJson) and whether writes are possible
///   GET  /api/meta?loop=ID the loop's names, units, cycle and DMC-alone reference
///   GET  /api/events?loop=ID[&samples=N&cycles=M][&tail=T]  server-sent events, one "feed"
///        event per batch (at most 10 per second, a status at least each second):
///        {"samples", "cycles", "status", "next", "skipped"} from the Monitor's own joins
///        (LiveFeed), resuming after sample N and cycle M (tail: from the last T samples)
///   GET  /api/history?loop=ID&from=A&to=B  {"samples", "cycles"}: the joined samples A..B (at
///        most 5000) and the complete cycles among them, replayed from the SQLite log as the
///        export would give them (log_replay.h), reading only that stretch of the log
///   POST /api/setpoint?loop=ID {"values": [...]}, POST /api/command?loop=ID
///        {"command": "LEARNING_OFF"}: need the token; answered with the Delivery once every
///        matched reader acknowledged it (or 2 s passed). 401 without the token, 403 on a
///        read-only page, 400 for a bad body, 404 for an unknown loop, 503 while no
///        controller has published a status for the loop.
/// The page shows the controller's answer from its status: the learning flag, the mode and
/// the set point it worked towards.
class HmiServer {
 public:
  /// @param operators null: a read-only page (every write is refused with 403).
  /// All references must outlive the server.
  HmiServer(HmiSettings settings, const Monitor& hub, LiveFeed& feed, LogMeta meta,
            OperatorPort* operators);
  ~HmiServer();
  HmiServer(const HmiServer&) = delete;
  HmiServer& operator=(const HmiServer&) = delete;

  /// Binds and starts serving on a thread of its own.
  /// @throws std::runtime_error when the address cannot be bound.
  void Start();
  /// Ends every open event stream and stops serving. Idempotent.
  void Stop();
  int port() const { return port_; }
  /// http://host:port/
  std::string url() const;

 private:
  class Routes;

  const HmiSettings settings_;
  LiveFeed& feed_;
  std::unique_ptr<Routes> routes_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  int port_ = 0;
};

/// A fresh random token for the writes (32 hex digits from std::random_device).
std::string MakeOperatorToken();

}  // namespace neurodmc::monitor::hmi
