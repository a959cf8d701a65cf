#include "tools/monitor/hmi/hmi_server.h"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "tools/monitor/hmi/hmi_assets.h"
#include "tools/monitor/hmi/hmi_json.h"
#include "tools/monitor/log_reader.h"
#include "tools/monitor/log_replay.h"

namespace neurodmc::monitor::hmi {

namespace {

constexpr std::size_t kServerThreads = 64;  // open pages at once, and their requests
constexpr std::size_t kMaxHistorySamples = 5000;
constexpr std::size_t kMaxBatchSamples = 5000;
constexpr auto kEventInterval = std::chrono::milliseconds(100);  // at most 10 events a second
constexpr auto kEventWait = std::chrono::milliseconds(1000);     // a status at least each second

void Reply(httplib::Response& res, int status, const Json& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body.dump(), "application/json");
}

void Refuse(httplib::Response& res, int status, const std::string& why) {
  Reply(res, status, {{"error", why}});
}

std::uint64_t ParamOr(const httplib::Request& req, const char* name, std::uint64_t fallback) {
  if (!req.has_param(name)) return fallback;
  const std::string text = req.get_param_value(name);
  std::size_t used = 0;
  const unsigned long long value = std::stoull(text, &used);  // throws on no digits
  if (used != text.size()) throw std::invalid_argument(std::string("bad ") + name + ": " + text);
  return value;
}

// Compares in time independent of where the strings differ.
bool SameToken(const std::string& given, const std::string& token) {
  if (given.size() != token.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < token.size(); ++i)
    diff |= static_cast<unsigned char>(given[i] ^ token[i]);
  return diff == 0;
}

std::string ReadFileOrEmpty(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

class HmiServer::Routes {
 public:
  Routes(const HmiSettings& settings, const Monitor& hub, LiveFeed& feed, LogMeta meta,
         OperatorPort* operators)
      : settings_(settings), hub_(hub), feed_(feed), meta_(std::move(meta)), operators_(operators) {
    dygraph_js_ = ReadFileOrEmpty(settings_.dygraphs_dir + "/dygraph.min.js");
    dygraph_css_ = ReadFileOrEmpty(settings_.dygraphs_dir + "/dygraph.min.css");
    if (dygraph_js_.empty()) {
      spdlog::warn("no dygraph.min.js in '{}' (Debian's libjs-dygraphs): the page has no charts",
                   settings_.dygraphs_dir);
    }
  }

  void Install(httplib::Server& server) {
    server.Get("/", [](const auto&, auto& res) { Page(res, "index.html"); });
    server.Get("/loop", [](const auto&, auto& res) { Page(res, "loop.html"); });
    server.Get("/hmi.js", [](const auto&, auto& res) { Page(res, "hmi.js"); });
    server.Get("/hmi.css", [](const auto&, auto& res) { Page(res, "hmi.css"); });
    server.Get("/dygraph.min.js", [this](const auto&, auto& res) {
      Library(res, dygraph_js_, "application/javascript");
    });
    server.Get("/dygraph.min.css",
               [this](const auto&, auto& res) { Library(res, dygraph_css_, "text/css"); });
    server.Get("/api/loops", [this](const auto&, auto& res) { Loops(res); });
    server.Get("/api/meta", [this](const auto& req, auto& res) { Meta(req, res); });
    server.Get("/api/history", [this](const auto& req, auto& res) { History(req, res); });
    server.Get("/api/events", [this](const auto& req, auto& res) { Events(req, res); });
    server.Post("/api/setpoint", [this](const auto& req, auto& res) { SetPoint(req, res); });
    server.Post("/api/command", [this](const auto& req, auto& res) { Command(req, res); });
    server.set_exception_handler([](const auto&, auto& res, std::exception_ptr e) {
      try {
        std::rethrow_exception(e);
      } catch (const std::invalid_argument& bad) {
        Refuse(res, 400, bad.what());
      } catch (const std::exception& failed) {
        Refuse(res, 500, failed.what());
      }
    });
  }

 private:
  static void Page(httplib::Response& res, std::string_view name) {
    const Asset* asset = FindAsset(name);
    if (asset == nullptr) return Refuse(res, 404, "no such page");
    res.set_content(std::string(asset->body), std::string(asset->content_type));
  }

  static void Library(httplib::Response& res, const std::string& body, const char* type) {
    if (body.empty()) {
      return Refuse(res, 404, "Debian's libjs-dygraphs is not installed on the monitor's machine");
    }
    res.set_header("Cache-Control", "max-age=3600");
    res.set_content(body, type);
  }

  // The snapshot of @p loop_id, or nullopt when the monitor does not take that loop.
  std::optional<LoopSnapshot> Find(const std::string& loop_id) const {
    for (LoopSnapshot& s : hub_.Snapshot(0).loops) {
      if (s.loop_id == loop_id) return s;
    }
    if (!hub_.options().all_loops && loop_id == hub_.options().loop_id) {
      LoopSnapshot empty;  // its loop, before its first sample
      empty.loop_id = loop_id;
      return empty;
    }
    return std::nullopt;
  }

  std::optional<LoopSnapshot> Loop(const httplib::Request& req, httplib::Response& res) const {
    const std::string loop_id = req.get_param_value("loop");
    std::optional<LoopSnapshot> found = Find(loop_id);
    if (!found) Refuse(res, 404, "this monitor takes no loop '" + loop_id + "'");
    return found;
  }

  void Loops(httplib::Response& res) const {
    Json loops = Json::array();
    std::vector<LoopSnapshot> snapshots = hub_.Snapshot(0).loops;
    if (snapshots.empty() && !hub_.options().all_loops)
      snapshots.push_back(*Find(hub_.options().loop_id));
    for (const LoopSnapshot& s : snapshots) loops.push_back(StatusJson(s));
    Reply(res, 200,
          {{"domain", meta_.domain}, {"loops", loops}, {"read_only", operators_ == nullptr}});
  }

  void Meta(const httplib::Request& req, httplib::Response& res) const {
    const auto loop = Loop(req, res);
    if (!loop) return;
    std::vector<ReferenceCycle> reference;
    if (!settings_.dmc_alone_summary.empty()) {
      reference = ReadDmcAloneReference(settings_.dmc_alone_summary, loop->loop_id,
                                        meta_.shape.num_outputs);
    }
    Json body = LoopMetaJson(loop->loop_id, meta_, reference, settings_.limits);
    body["read_only"] = operators_ == nullptr;
    Reply(res, 200, body);
  }

  void History(const httplib::Request& req, httplib::Response& res) const {
    const auto loop = Loop(req, res);
    if (!loop) return;
    const std::uint64_t from = ParamOr(req, "from", 0);
    const std::uint64_t to = ParamOr(req, "to", from + kMaxHistorySamples - 1);
    const ReplayedLoop replay =
        ReplayLoop(ReadSampleLog(settings_.db, loop->loop_id, 0, SeqWindow{from, to}), meta_.shape,
                   loop->loop_id);
    Json samples = Json::array();
    for (const JoinedSample& s : replay.joined) {
      if (s.sequence_number < from || s.sequence_number > to) continue;
      if (samples.size() == kMaxHistorySamples) break;
      samples.push_back(SampleJson(s));
    }
    Json cycles = Json::array();
    const auto length = static_cast<std::uint64_t>(meta_.shape.cycle_samples);
    for (const CycleResult& c : replay.cycles) {
      if (c.first_sequence >= from && c.first_sequence + length - 1 <= to) {
        cycles.push_back(CycleJson(c));
      }
    }
    Reply(res, 200, {{"samples", samples}, {"cycles", cycles}});
  }

  void Events(const httplib::Request& req, httplib::Response& res) {
    const auto loop = Loop(req, res);
    if (!loop) return;
    struct Stream {
      FeedCursor cursor;
      std::chrono::steady_clock::time_point last_sent{};
    };
    auto stream = std::make_shared<Stream>();
    stream->cursor = {ParamOr(req, "samples", 0), ParamOr(req, "cycles", 0)};
    if (req.has_param("tail")) {  // a new page: the last `tail` samples, not the oldest kept
      const std::uint64_t joined = feed_.Joined(loop->loop_id);
      stream->cursor.samples = joined - std::min(joined, ParamOr(req, "tail", 0));
    }
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, stream, loop_id = loop->loop_id](std::size_t, httplib::DataSink& sink) {
          std::this_thread::sleep_until(stream->last_sent + kEventInterval);
          FeedBatch batch = feed_.Since(loop_id, stream->cursor, kMaxBatchSamples, kEventWait);
          if (feed_.closed()) return false;
          stream->last_sent = std::chrono::steady_clock::now();
          Json samples = Json::array(), cycles = Json::array();
          for (const JoinedSample& s : batch.samples) samples.push_back(SampleJson(s));
          for (const CycleResult& c : batch.cycles) cycles.push_back(CycleJson(c));
          const std::optional<LoopSnapshot> status = Find(loop_id);
          const Json event = {
              {"samples", samples},
              {"cycles", cycles},
              {"status", status ? StatusJson(*status) : Json(nullptr)},
              {"next", {{"samples", batch.next.samples}, {"cycles", batch.next.cycles}}},
              {"skipped", batch.skipped}};
          stream->cursor = batch.next;
          const std::string text = "event: feed\ndata: " + event.dump() + "\n\n";
          return sink.write(text.data(), text.size());
        });
  }

  // The loop of a write that passed the token check and has a controller to answer it; else
  // nullopt (the refusal is written).
  std::optional<LoopSnapshot> WriteTarget(const httplib::Request& req,
                                          httplib::Response& res) const {
    if (!MayWrite(req, res)) return std::nullopt;
    std::optional<LoopSnapshot> loop = Loop(req, res);
    if (loop && loop->controllers == 0) {
      Refuse(res, 503,
             "no controller has published a status for loop '" + loop->loop_id +
                 "': the action would go to no one");
      return std::nullopt;
    }
    return loop;
  }

  bool MayWrite(const httplib::Request& req, httplib::Response& res) const {
    if (operators_ == nullptr) {
      Refuse(res, 403, "this monitor serves a read-only page (--http-read-only)");
      return false;
    }
    const std::string header = req.get_header_value("Authorization");
    const std::string prefix = "Bearer ";
    if (header.compare(0, prefix.size(), prefix) != 0 ||
        !SameToken(header.substr(prefix.size()), settings_.token)) {
      Refuse(res, 401, "a write needs the operator token that neurodmc-monitor printed at start");
      return false;
    }
    return true;
  }

  static void Answer(httplib::Response& res, const Delivery& delivery, Json action) {
    action["id"] = delivery.id;
    action["readers"] = delivery.readers;
    action["written"] = delivery.written;
    action["acknowledged"] = delivery.acknowledged;
    if (!delivery.written) {
      action["error"] = "the DDS writer refused the sample";
      return Reply(res, 500, action);
    }
    Reply(res, 200, action);
  }

  void SetPoint(const httplib::Request& req, httplib::Response& res) const {
    const auto loop = WriteTarget(req, res);
    if (!loop) return;
    const Eigen::VectorXd values = ParseSetPointRequest(req.body, meta_.shape.num_outputs);
    const Delivery delivery =
        operators_->SendSetPoint(loop->loop_id, loop->latest.sample_time, values);
    spdlog::info("web: set point {} for loop '{}' ({} readers, acknowledged: {})",
                 VectorJson(values).dump(), loop->loop_id, delivery.readers, delivery.acknowledged);
    Answer(res, delivery, {{"action", "setpoint"}, {"values", VectorJson(values)}});
  }

  void Command(const httplib::Request& req, httplib::Response& res) const {
    const auto loop = WriteTarget(req, res);
    if (!loop) return;
    const neurodmc::CommandKind kind = ParseCommandRequest(req.body);
    const Delivery delivery = operators_->SendCommand(loop->loop_id, kind);
    spdlog::info("web: command {} (id {}) for loop '{}' ({} readers, acknowledged: {})",
                 CommandName(kind), delivery.id, loop->loop_id, delivery.readers,
                 delivery.acknowledged);
    Answer(res, delivery, {{"action", "command"}, {"command", CommandName(kind)}});
  }

  const HmiSettings& settings_;
  const Monitor& hub_;
  LiveFeed& feed_;
  const LogMeta meta_;
  OperatorPort* const operators_;
  std::string dygraph_js_, dygraph_css_;
};

HmiServer::HmiServer(HmiSettings settings, const Monitor& hub, LiveFeed& feed, LogMeta meta,
                     OperatorPort* operators)
    : settings_(std::move(settings)),
      feed_(feed),
      routes_(std::make_unique<Routes>(settings_, hub, feed, std::move(meta), operators)),
      server_(std::make_unique<httplib::Server>()) {
  routes_->Install(*server_);
  // httplib's default also sets SO_REUSEPORT, with which a second monitor on the same port
  // would silently take half of the page's connections. SO_REUSEADDR alone lets a restarted
  // monitor have its port back at once, and a taken port fails to bind.
  server_->set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  // Each open page holds a thread for its event stream: httplib's default pool (8 on this
  // machine) would leave a ninth page, and every request after it, waiting.
  server_->new_task_queue = [] { return new httplib::ThreadPool(kServerThreads); };
}

HmiServer::~HmiServer() { Stop(); }

void HmiServer::Start() {
  port_ = settings_.port == 0
              ? server_->bind_to_any_port(settings_.host)
              : (server_->bind_to_port(settings_.host, settings_.port) ? settings_.port : -1);
  if (port_ <= 0) {
    throw std::runtime_error("--http: cannot listen on " + settings_.host + ":" +
                             std::to_string(settings_.port) + " (in use, or not an address here)");
  }
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  // Until it runs, httplib's stop() does nothing (and a Stop() now would wait forever).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!server_->is_running()) {
    if (std::chrono::steady_clock::now() > deadline) {
      throw std::runtime_error("--http: the server did not start within 30 s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void HmiServer::Stop() {
  feed_.Close();  // every event stream returns
  if (thread_.joinable()) {
    server_->stop();
    thread_.join();
  }
}

std::string HmiServer::url() const {
  return "http://" + settings_.host + ":" + std::to_string(port_) + "/";
}

std::string MakeOperatorToken() {
  std::random_device random;
  std::string token;
  char hex[9];
  for (int i = 0; i < 4; ++i) {
    std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(random()));
    token += hex;
  }
  return token;
}

}  // namespace neurodmc::monitor::hmi
