// The web page's server without DDS and without a browser: its requests' checks, the live
// feed, the JSON's exactness, and every route through a real HTTP client on loopback.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <future>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>

#include "tests/monitor/monitor_test_support.h"
#include "tools/monitor/hmi/hmi_json.h"
#include "tools/monitor/hmi/hmi_server.h"
#include "tools/monitor/hmi/http_address.h"
#include "tools/monitor/hmi/live_feed.h"
#include "tools/monitor/hmi/operator_action.h"

// After Eigen: httplib.h includes <resolv.h>, whose macro _res renames a parameter of
// Eigen's product kernels.
#include <httplib.h>

namespace neurodmc::monitor::hmi {
namespace {

using namespace std::chrono_literals;
using monitor::testing::Feed;
using monitor::testing::MakeMeasurement;
using monitor::testing::SmallMeta;
using monitor::testing::SmallShape;
using monitor::testing::TestFolder;

TEST(OperatorActionTest, ASetPointNeedsOneFiniteNumberPerCv) {
  const Eigen::VectorXd r = ParseSetPointRequest(R"({"values": [96.75, 0.1]})", 2);
  EXPECT_EQ(r, Eigen::Vector2d(96.75, 0.1));
  for (const char* bad :
       {"[1, 2]", "{}", "not json", R"({"values": [1]})", R"({"values": [1, "2"]})",
        R"({"values": [1, null]})", R"({"values": [1, 2, 3]})", R"({"values": 1})"}) {
    EXPECT_THROW(ParseSetPointRequest(bad, 2), std::invalid_argument) << bad;
  }
  try {
    ParseSetPointRequest(R"({"values": [1]})", 2);
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "a set point needs 2 values (one per CV), not 1");
  }
}

TEST(OperatorActionTest, ACommandIsOneOfTheIdlKindsWithoutAnArgument) {
  EXPECT_EQ(ParseCommandRequest(R"({"command": "LEARNING_OFF"})"), neurodmc::LEARNING_OFF);
  EXPECT_EQ(ParseCommandRequest(R"({"command": "MANUAL"})"), neurodmc::MANUAL);
  EXPECT_EQ(CommandName(neurodmc::SAVE_WEIGHTS), "SAVE_WEIGHTS");
  EXPECT_THROW(ParseCommandRequest(R"({"command": "learning_off"})"), std::invalid_argument);
  EXPECT_THROW(ParseCommandRequest(R"({"command": 1})"), std::invalid_argument);
  EXPECT_THROW(ParseCommandRequest(R"({"command": "SAVE_WEIGHTS", "argument": "/etc/x"})"),
               std::invalid_argument);
}

TEST(HttpAddressTest, APortAloneListensOnLoopback) {
  const HttpAddress alone = ParseHttpAddress("8080");
  EXPECT_EQ(alone.host, "127.0.0.1");
  EXPECT_EQ(alone.port, 8080);
  const HttpAddress any = ParseHttpAddress("0.0.0.0:0");
  EXPECT_EQ(any.host, "0.0.0.0");
  EXPECT_EQ(any.port, 0);
  for (const char* bad : {"", ":80", "host:", "80a", "70000", "127.0.0.1:-1"}) {
    EXPECT_THROW(ParseHttpAddress(bad), std::invalid_argument) << bad;
  }
}

TEST(HmiJsonTest, NumbersReadBackBitForBitAndNonFiniteOnesAreNull) {
  JoinedSample s;
  s.sequence_number = 7;
  s.sample_time = 21.0;
  s.y = Eigen::Vector2d(0.1 + 0.2, std::nextafter(96.25, 100.0));
  s.u = Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity());
  const Json back = Json::parse(SampleJson(s).dump());
  EXPECT_EQ(back["seq"], 7);
  EXPECT_EQ(back["y"][0].get<double>(), 0.1 + 0.2);
  EXPECT_EQ(back["y"][1].get<double>(), std::nextafter(96.25, 100.0));
  EXPECT_TRUE(back["u"][0].is_null());
  EXPECT_TRUE(back["u"][1].is_null());
  EXPECT_TRUE(back["d"].is_null());  // its topic did not come
}

JoinedSample SampleNumber(std::uint64_t k) {
  JoinedSample s;
  s.sequence_number = k;
  return s;
}

TEST(LiveFeedTest, ACursorGetsEachSampleOnceAndASlowOneIsToldWhatItMissed) {
  LiveFeed feed(3);
  for (std::uint64_t k = 0; k < 5; ++k) feed.OnJoined("a", SampleNumber(k));
  feed.OnCycle("a", CycleResult{1, 0, {}});
  EXPECT_EQ(feed.Joined("a"), 5u);
  EXPECT_EQ(feed.Joined("b"), 0u);

  FeedBatch batch = feed.Since("a", {0, 0}, 10, 0ms);
  EXPECT_EQ(batch.skipped, 2u);  // capacity 3: samples 0 and 1 are gone
  ASSERT_EQ(batch.samples.size(), 3u);
  EXPECT_EQ(batch.samples.front().sequence_number, 2u);
  EXPECT_EQ(batch.cycles.size(), 1u);
  EXPECT_EQ(batch.next.samples, 5u);
  EXPECT_EQ(batch.next.cycles, 1u);

  const FeedBatch two = feed.Since("a", {3, 1}, 1, 0ms);  // at most one
  ASSERT_EQ(two.samples.size(), 1u);
  EXPECT_EQ(two.samples[0].sequence_number, 3u);
  EXPECT_EQ(two.next.samples, 4u);
  EXPECT_TRUE(feed.Since("a", {99, 1}, 10, 0ms).samples.empty());  // a cursor from the future
  EXPECT_TRUE(feed.Since("b", {0, 0}, 10, 0ms).samples.empty());
}

TEST(LiveFeedTest, AWaitingReaderWakesForANewSampleAndForClose) {
  LiveFeed feed;
  auto waiting = std::async(std::launch::async, [&] { return feed.Since("a", {0, 0}, 10, 60s); });
  feed.OnJoined("a", SampleNumber(0));
  ASSERT_EQ(waiting.wait_for(30s), std::future_status::ready);
  EXPECT_EQ(waiting.get().samples.size(), 1u);

  auto closing = std::async(std::launch::async, [&] { return feed.Since("a", {1, 0}, 10, 60s); });
  feed.Close();
  ASSERT_EQ(closing.wait_for(30s), std::future_status::ready);
  EXPECT_TRUE(closing.get().samples.empty());
  EXPECT_TRUE(feed.closed());
}

// Records what the page asked for, in place of the DDS writers.
class FakeOperatorPort final : public OperatorPort {
 public:
  Delivery SendSetPoint(const std::string& loop_id, double sample_time,
                        const Eigen::VectorXd& values) override {
    set_points.push_back({loop_id, values});
    last_time = sample_time;
    return {0, 2, true, true};
  }
  Delivery SendCommand(const std::string& loop_id, neurodmc::CommandKind kind) override {
    commands.push_back({loop_id, kind});
    return {++id, 1, true, true};
  }
  std::vector<std::pair<std::string, Eigen::VectorXd>> set_points;
  std::vector<std::pair<std::string, neurodmc::CommandKind>> commands;
  double last_time = -1.0;
  std::uint64_t id = 41;
};

class HmiServerTest : public ::testing::Test {
 protected:
  static constexpr const char* kToken = "0123456789abcdef0123456789abcdef";

  void SetUp() override {
    db_ = TestFolder("hmi-" +
                     std::string(::testing::UnitTest::GetInstance()->current_test_info()->name())) +
          "/log.sqlite";
    log_ = std::make_unique<SampleLog>(db_, SmallMeta("a"), RecordingRun{"test", true});
    hub_ = std::make_unique<Monitor>(MonitorOptions{"a", false, SmallShape(4)}, log_.get(), &feed_);
  }
  void TearDown() override {
    if (server_) server_->Stop();
  }

  void Serve(OperatorPort* operators, std::string dygraphs_dir = "") {
    HmiSettings settings;
    settings.token = kToken;
    settings.db = db_;
    settings.dygraphs_dir = std::move(dygraphs_dir);
    server_ = std::make_unique<HmiServer>(settings, *hub_, feed_, SmallMeta("a"), operators);
    server_->Start();
    ASSERT_GT(server_->port(), 0);
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    client_->set_read_timeout(30, 0);
  }

  void FeedSamples(std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) Feed(*hub_, k);
    hub_->NoteController("a", "controller-1");
    ASSERT_TRUE(log_->Flush(30s));
  }

  // The status and body of a POST, with @p token (none when empty).
  std::pair<int, Json> Post(const std::string& path, const std::string& body,
                            const std::string& token = kToken) {
    httplib::Headers headers;
    if (!token.empty()) headers.emplace("Authorization", "Bearer " + token);
    const auto res = client_->Post(path.c_str(), headers, body, "application/json");
    EXPECT_TRUE(res) << httplib::to_string(res.error());
    if (!res) return {0, nullptr};
    return {res->status, Json::parse(res->body)};
  }

  Json Get(const std::string& path) {
    const auto res = client_->Get(path.c_str());
    EXPECT_TRUE(res && res->status == 200) << path;
    return res ? Json::parse(res->body) : Json();
  }

  std::string db_;
  LiveFeed feed_;
  std::unique_ptr<SampleLog> log_;
  std::unique_ptr<Monitor> hub_;
  std::unique_ptr<HmiServer> server_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(HmiServerTest, AWriteNeedsTheTokenAndAController) {
  FakeOperatorPort port;
  Serve(&port);
  const std::string learning_off = R"({"command": "LEARNING_OFF"})";
  EXPECT_EQ(Post("/api/command?loop=a", learning_off, "").first, 401);
  EXPECT_EQ(Post("/api/command?loop=a", learning_off, std::string(32, '0')).first, 401);
  EXPECT_EQ(Post("/api/command?loop=a", learning_off, std::string(kToken) + "0").first, 401);
  const auto [no_controller, why] = Post("/api/command?loop=a", learning_off);
  EXPECT_EQ(no_controller, 503);
  EXPECT_NE(why["error"].get<std::string>().find("no controller"), std::string::npos);
  EXPECT_TRUE(port.commands.empty());

  FeedSamples(6);
  const auto [ok, reply] = Post("/api/command?loop=a", learning_off);
  ASSERT_EQ(ok, 200) << reply;
  EXPECT_EQ(reply["command"], "LEARNING_OFF");
  EXPECT_EQ(reply["id"], 42);
  EXPECT_TRUE(reply["acknowledged"]);
  ASSERT_EQ(port.commands.size(), 1u);
  EXPECT_EQ(port.commands[0], std::make_pair(std::string("a"), neurodmc::LEARNING_OFF));

  EXPECT_EQ(Post("/api/command?loop=a", R"({"command": "SELF_DESTRUCT"})").first, 400);
  EXPECT_EQ(Post("/api/command?loop=b", learning_off).first, 404);
  EXPECT_EQ(Post("/api/setpoint?loop=a", R"({"values": [1]})").first, 400);
  const auto [set, answer] =
      Post("/api/setpoint?loop=a", R"({"values": [0.30000000000000004, -2]})");
  ASSERT_EQ(set, 200) << answer;
  ASSERT_EQ(port.set_points.size(), 1u);
  EXPECT_EQ(port.set_points[0].second, Eigen::Vector2d(0.1 + 0.2, -2.0));
  EXPECT_EQ(port.last_time, 15.0);      // the latest measurement's time: sample 5
  EXPECT_EQ(port.commands.size(), 1u);  // the refused ones sent nothing
}

TEST_F(HmiServerTest, AReadOnlyPageRefusesEveryWrite) {
  Serve(nullptr);
  FeedSamples(2);
  EXPECT_EQ(Post("/api/command?loop=a", R"({"command": "AUTO"})").first, 403);
  EXPECT_EQ(Post("/api/setpoint?loop=a", R"({"values": [1, 2]})").first, 403);
  EXPECT_TRUE(Get("/api/loops")["read_only"]);
}

TEST_F(HmiServerTest, TheLoopsHistoryAndEventsGiveTheMonitorsSamples) {
  Serve(nullptr);
  FeedSamples(12);
  const Json loops = Get("/api/loops");
  ASSERT_EQ(loops["loops"].size(), 1u);
  EXPECT_EQ(loops["loops"][0]["loop_id"], "a");
  EXPECT_EQ(loops["loops"][0]["samples"], 12);
  EXPECT_EQ(loops["loops"][0]["learning"], true);
  EXPECT_EQ(Get("/api/meta?loop=a")["outputs"], Json({"x_d", "x_b"}));
  EXPECT_EQ(Get("/api/meta?loop=a")["units"]["inputs"], Json({"lb/min", "lb/min"}));

  // History from the log: samples 3..6, each CV value the measurement's bit for bit.
  const Json history = Get("/api/history?loop=a&from=3&to=6");
  ASSERT_EQ(history["samples"].size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const Json& s = history["samples"][i];
    const neurodmc::Measurement m = MakeMeasurement("a", 3 + i);
    EXPECT_EQ(s["seq"], 3 + i);
    EXPECT_EQ(s["y"][0].get<double>(), m.values()[0]);
    EXPECT_EQ(s["y"][1].get<double>(), m.values()[1]);
  }
  EXPECT_EQ(history["cycles"].size(), 0u);  // no cycle lies wholly in 3..6
  EXPECT_EQ(Get("/api/history?loop=a&from=4&to=7")["cycles"].size(), 1u);

  // The live feed: the last 3 joined samples (the last two wait for sample 12's topics).
  std::string text;
  const auto res = client_->Get("/api/events?loop=a&tail=3", [&](const char* data, size_t n) {
    text.append(data, n);
    return text.find("\n\n") == std::string::npos;  // one event is enough
  });
  ASSERT_EQ(text.rfind("event: feed\ndata: ", 0), 0u) << text;
  const Json event = Json::parse(text.substr(text.find("data: ") + 6));
  ASSERT_EQ(event["samples"].size(), 3u);
  const std::uint64_t joined = feed_.Joined("a");
  EXPECT_EQ(event["samples"][2]["seq"], joined - 1);
  EXPECT_EQ(event["next"]["samples"], joined);
  EXPECT_EQ(event["cycles"].size(), joined / 4);
  EXPECT_EQ(event["status"]["samples"], 12);

  const auto missing = client_->Get("/api/history?loop=elsewhere");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

TEST_F(HmiServerTest, ManyOpenPagesLeaveRoomForRequests) {
  Serve(nullptr);
  FeedSamples(4);
  std::atomic<bool> done{false};
  std::atomic<int> streaming{0};
  std::vector<std::thread> pages;
  for (int i = 0; i < 12; ++i) {  // more than httplib's default pool of 8
    pages.emplace_back([&] {
      httplib::Client page("127.0.0.1", server_->port());
      bool counted = false;
      page.Get("/api/events?loop=a", [&](const char*, size_t) {
        if (!counted) streaming.fetch_add(1);
        counted = true;
        return !done.load();  // a status comes at least each second: it ends then
      });
    });
  }
  ASSERT_TRUE(monitor::testing::WaitUntil([&] { return streaming.load() == 12; }, 30s));
  const auto loops = client_->Get("/api/loops");
  EXPECT_TRUE(loops && loops->status == 200);
  done = true;
  for (std::thread& page : pages) page.join();
}

TEST_F(HmiServerTest, ItServesItsPagesAndNamesAMissingChartLibrary) {
  Serve(nullptr, TestFolder("hmi-no-dygraphs"));
  for (const char* page : {"/", "/loop", "/hmi.js", "/hmi.css"}) {
    const auto res = client_->Get(page);
    ASSERT_TRUE(res) << page;
    EXPECT_EQ(res->status, 200) << page;
    EXPECT_FALSE(res->body.empty()) << page;
  }
  const auto chart = client_->Get("/dygraph.min.js");
  ASSERT_TRUE(chart);
  EXPECT_EQ(chart->status, 404);
  EXPECT_NE(chart->body.find("libjs-dygraphs"), std::string::npos);
}

TEST(HmiServerLoopsTest, AMonitorOfEveryLoopListsEachWithAPageOfItsOwn) {
  const std::string db = TestFolder("hmi-all-loops") + "/log.sqlite";
  LiveFeed feed;
  SampleLog log(db, SmallMeta("", true), RecordingRun{"test", true});
  Monitor hub({"", true, SmallShape(4)}, &log, &feed);
  for (std::uint64_t k = 0; k < 8; ++k) {
    Feed(hub, k, "east");
    if (k < 5) Feed(hub, k, "west");
  }
  ASSERT_TRUE(log.Flush(30s));
  HmiSettings settings;
  settings.db = db;
  HmiServer server(settings, hub, feed, SmallMeta("", true), nullptr);
  server.Start();
  httplib::Client client("127.0.0.1", server.port());
  const auto loops = client.Get("/api/loops");
  ASSERT_TRUE(loops);
  const Json list = Json::parse(loops->body)["loops"];
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0]["loop_id"], "east");
  EXPECT_EQ(list[0]["samples"], 8);
  EXPECT_EQ(list[1]["loop_id"], "west");
  EXPECT_EQ(list[1]["samples"], 5);
  const auto west = client.Get("/api/history?loop=west");
  ASSERT_TRUE(west);
  ASSERT_EQ(west->status, 200) << west->body;
  EXPECT_EQ(Json::parse(west->body)["samples"].back()["seq"], 4);  // its own, not east's
  const auto nowhere = client.Get("/api/meta?loop=north");
  ASSERT_TRUE(nowhere);
  EXPECT_EQ(nowhere->status, 404);
}

TEST(HmiServerStartTest, AnAddressInUseIsRefusedWithTheAddress) {
  LiveFeed feed;
  Monitor hub({"a", false, SmallShape(4)}, nullptr, &feed);
  HmiServer first({}, hub, feed, SmallMeta("a"), nullptr);
  first.Start();
  HmiSettings taken;
  taken.port = first.port();
  HmiServer second(taken, hub, feed, SmallMeta("a"), nullptr);
  try {
    second.Start();
    FAIL() << "two servers on one port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(first.port())),
              std::string::npos)
        << e.what();
  }
}

TEST(OperatorTokenTest, EachTokenIsFreshAnd32HexDigits) {
  const std::string a = MakeOperatorToken(), b = MakeOperatorToken();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_NE(a, b);
}

}  // namespace
}  // namespace neurodmc::monitor::hmi
