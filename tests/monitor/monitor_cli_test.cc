// The neurodmc-monitor binary: exit codes, a run that stops by itself at --samples, a kill
// -9 in the middle of a run, and --export.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "idl/participant.h"
#include "idl/typed_writer.h"
#include "idl/wire_vector.h"
#include "tests/monitor/monitor_test_support.h"
#include "tests/support/test_domain.h"
#include "tools/keystore/throwaway_keystore.h"
#include "tools/metrics/cycle_accumulator.h"
#include "tools/monitor/log_reader.h"
#include "tools/monitor/sqlite_db.h"
#include "tools/process/child_process.h"

// After Eigen: httplib.h includes <resolv.h>, whose macro _res renames a parameter of
// Eigen's product kernels.
#include <httplib.h>

namespace neurodmc::monitor {
namespace {

using namespace std::chrono_literals;
using neurodmc::testing::TestDomain;
using neurodmc::testing::TestLoopId;
using process::ChildProcess;
using testing::MakeControlAction;
using testing::MakeDisturbance;
using testing::MakeMeasurement;
using testing::MakeSetPoint;
using testing::MakeStatus;
using testing::TestFolder;
using testing::WaitUntil;

std::string MonitorBinary() { return std::string(NEURODMC_BINARY_DIR) + "/bin/neurodmc-monitor"; }
std::string Scenario() {
  return std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/wood_berry.yaml";
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json ReadJson(const std::string& path) {
  return nlohmann::json::parse(ReadFile(path), nullptr, false);
}

int RunMonitor(std::vector<std::string> args, const std::string& log) {
  args.insert(args.begin(), MonitorBinary());
  ChildProcess child(args, log);
  return child.Wait(60s).value_or(-1);
}

std::int64_t Rows(const std::string& path, const std::string& table) {
  if (!std::filesystem::exists(path)) return -1;
  try {
    SqliteDb db(path, SqliteDb::Mode::kReadOnly);
    return std::stoll(db.QueryText("SELECT COUNT(*) FROM " + table));
  } catch (const std::exception&) {
    return -1;  // not created yet
  }
}

// A plant and a controller in the test process, publishing Wood-Berry-sized samples.
struct Publisher {
  explicit Publisher(int domain)
      : participant(domain),
        measurement(participant),
        disturbance(participant),
        set_point(participant),
        control(participant),
        status(participant) {}
  bool WaitForMonitor(std::chrono::seconds timeout) {
    return measurement.WaitForMatch(timeout) && disturbance.WaitForMatch(timeout) &&
           set_point.WaitForMatch(timeout) && control.WaitForMatch(timeout) &&
           status.WaitForMatch(timeout);
  }
  void Publish(const std::string& loop, std::uint64_t k) {
    ASSERT_TRUE(disturbance.Write(MakeDisturbance(loop, k)));
    ASSERT_TRUE(measurement.Write(MakeMeasurement(loop, k)));
    ASSERT_TRUE(control.Write(MakeControlAction(loop, k)));
    ASSERT_TRUE(status.Write(MakeStatus(loop, k)));
  }
  // Publishes sample k and waits until the monitor has recorded it: paced like a lockstep
  // loop. (Unpaced, a KEEP_LAST writer may overwrite samples that a reader in another
  // process dropped because it had not matched the writer yet, before they are repaired.)
  void PublishAndWait(const std::string& loop, std::uint64_t k, const std::string& db) {
    Publish(loop, k);
    const auto n = static_cast<std::int64_t>(k + 1);
    ASSERT_TRUE(WaitUntil(
        [&] {
          return Rows(db, "measurement") == n && Rows(db, "disturbance") == n &&
                 Rows(db, "control_action") == n && Rows(db, "controller_status") == n;
        },
        20000ms))
        << "sample " << k << ": " << Rows(db, "measurement") << " measurements";
  }
  dds::Participant participant;
  dds::TypedWriter<neurodmc::Measurement> measurement;
  dds::TypedWriter<neurodmc::Disturbance> disturbance;
  dds::TypedWriter<neurodmc::SetPoint> set_point;
  dds::TypedWriter<neurodmc::ControlAction> control;
  dds::TypedWriter<neurodmc::ControllerStatus> status;
};

TEST(MonitorCliTest, ExitCodesSayWhatWentWrong) {
  const std::string folder = TestFolder("cli_codes");
  EXPECT_EQ(RunMonitor({"--help"}, folder + "/help.log"), 0);
  EXPECT_NE(ReadFile(folder + "/help.log").find("--cycle-samples"), std::string::npos);

  EXPECT_EQ(RunMonitor({"--db", folder + "/a.sqlite"}, folder + "/no_config.log"), 2);
  EXPECT_NE(ReadFile(folder + "/no_config.log").find("--config is required"), std::string::npos);

  std::ofstream(folder + "/bad.yaml") << "plant: nowhere.yaml\n";
  EXPECT_EQ(RunMonitor({"--config", folder + "/bad.yaml", "--db", folder + "/b.sqlite"},
                       folder + "/bad_config.log"),
            2);
  EXPECT_NE(ReadFile(folder + "/bad_config.log").find("configuration error"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(folder + "/b.sqlite"));  // nothing made before the check

  // A participant that cannot be made (its QoS file does not exist).
  EXPECT_EQ(RunMonitor({"--config", Scenario(), "--db", folder + "/c.sqlite", "--qos",
                        folder + "/missing.xml", "--domain", std::to_string(TestDomain())},
                       folder + "/no_participant.log"),
            1);
  EXPECT_NE(ReadFile(folder + "/no_participant.log").find("fatal"), std::string::npos);

  EXPECT_NE(RunMonitor({"--export", folder + "/missing.sqlite"}, folder + "/no_db.log"), 0);

  // Every path it will write is checked before it records: exit 2, the option, the path.
  std::ofstream(folder + "/a_file") << "not a folder\n";
  EXPECT_EQ(RunMonitor({"--config", Scenario(), "--db", folder + "/d.sqlite", "--out",
                        folder + "/a_file/plots", "--domain", std::to_string(TestDomain())},
                       folder + "/bad_out.log"),
            2);
  EXPECT_NE(
      ReadFile(folder + "/bad_out.log").find("--out: cannot create " + folder + "/a_file/plots"),
      std::string::npos)
      << ReadFile(folder + "/bad_out.log");
  EXPECT_EQ(ReadFile(folder + "/bad_out.log").find("waiting for samples"), std::string::npos);
  std::ofstream(folder + "/notes.sqlite") << "my notes\n";
  EXPECT_EQ(RunMonitor({"--config", Scenario(), "--db", folder + "/notes.sqlite", "--domain",
                        std::to_string(TestDomain())},
                       folder + "/not_a_log.log"),
            2);
  EXPECT_NE(ReadFile(folder + "/not_a_log.log").find("is not a neurodmc-monitor sample log"),
            std::string::npos)
      << ReadFile(folder + "/not_a_log.log");
  EXPECT_EQ(ReadFile(folder + "/notes.sqlite"), "my notes\n") << "the file was touched";
}

TEST(MonitorCliTest, ABadWebPageAddressOrAnIdentityThatMayNotWriteStopsItBeforeDds) {
  const std::string folder = TestFolder("monitor-cli-http");
  const std::string domain = std::to_string(TestDomain());
  EXPECT_EQ(RunMonitor({"--config", Scenario(), "--db", folder + "/a.sqlite", "--domain", domain,
                        "--http", "127.0.0.1:99999"},
                       folder + "/bad_port.log"),
            2);
  EXPECT_NE(ReadFile(folder + "/bad_port.log").find("the port is above 65535"), std::string::npos)
      << ReadFile(folder + "/bad_port.log");
  EXPECT_EQ(RunMonitor({"--config", Scenario(), "--http-info", folder + "/i.json"},
                       folder + "/info_alone.log"),
            2);  // --http-info needs --http

  // The page writes set points and commands: a monitor's identity may not publish them.
  const keystore::ThrowawayKeystore keys(folder + "/keys",
                                         {{"watcher", "monitor"}, {"hmi", "operator"}});
  EXPECT_EQ(RunMonitor({"--config", Scenario(), "--db", folder + "/b.sqlite", "--domain", domain,
                        "--http", "0", "--security", keys.Enclave("watcher")},
                       folder + "/monitor_role.log"),
            2);
  const std::string refusal = ReadFile(folder + "/monitor_role.log");
  EXPECT_NE(refusal.find("(role monitor) may not publish"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("--http-read-only"), std::string::npos) << refusal;
  EXPECT_FALSE(std::filesystem::exists(folder + "/b.sqlite")) << "it recorded before refusing";
  // Read-only, that identity serves; an operator's serves the writing page.
  const auto serves = [&](const std::string& name, bool read_only) {
    const std::string info = folder + "/" + name + ".json";
    std::vector<std::string> args{
        "--config",        Scenario(), "--db",       folder + "/" + name + ".sqlite",
        "--domain",        domain,     "--http",     "0",
        "--http-info",     info,       "--duration", "1",
        "--view",          "none",     "--no-plots", "--security",
        keys.Enclave(name)};
    if (read_only) args.push_back("--http-read-only");
    EXPECT_EQ(RunMonitor(args, folder + "/" + name + ".log"), 0)
        << ReadFile(folder + "/" + name + ".log");
    EXPECT_EQ(ReadJson(info)["token"].get<std::string>().size(), 32u);
    EXPECT_EQ(std::filesystem::status(info).permissions() & std::filesystem::perms::others_read,
              std::filesystem::perms::none);
  };
  serves("watcher", true);
  serves("hmi", false);
}

TEST(MonitorCliTest, ItsWebPageDrawsTheScenariosLimits) {
  const std::string folder = TestFolder("monitor-cli-limits");
  const std::string info = folder + "/http.json";
  // Williams-Otto with F_a >= 0 (and a rate limit, which is not a level to draw).
  ChildProcess monitor(
      {MonitorBinary(), "--config",
       std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/williams_otto_paper_range.yaml",
       "--domain", std::to_string(TestDomain()), "--db", folder + "/log.sqlite", "--view", "none",
       "--no-plots", "--http", "0", "--http-info", info},
      folder + "/monitor.log");
  ASSERT_TRUE(WaitUntil([&] { return ReadJson(info).is_object(); }, 20000ms))
      << ReadFile(folder + "/monitor.log");
  httplib::Client client("127.0.0.1", ReadJson(info)["port"].get<int>());
  const auto meta = client.Get("/api/meta?loop=loop1");
  ASSERT_TRUE(meta && meta->status == 200) << ReadFile(folder + "/monitor.log");
  const nlohmann::json limits = nlohmann::json::parse(meta->body)["limits"];
  EXPECT_EQ(limits["u_min"], nlohmann::json({0.0, nullptr})) << limits;
  EXPECT_TRUE(limits["u_max"].is_null()) << limits;
  EXPECT_TRUE(limits["y_min"].is_null()) << limits;
  EXPECT_EQ(monitor.Stop(), 0) << ReadFile(folder + "/monitor.log");
}

TEST(MonitorCliTest, SigtermStopsItCleanlyAndItStillExports) {
  const std::string folder = TestFolder("cli_sigterm");
  const std::string db = folder + "/log.sqlite";
  ChildProcess monitor(
      {MonitorBinary(), "--config", Scenario(), "--domain", std::to_string(TestDomain()), "--db",
       db, "--view", "plain", "--no-plots", "--udp"},
      folder + "/monitor.log");
  // The database exists once the signal handler is in place.
  ASSERT_TRUE(WaitUntil([&] { return Rows(db, "measurement") == 0; }, 20000ms))
      << ReadFile(folder + "/monitor.log");
  EXPECT_EQ(monitor.Stop(), 0) << ReadFile(folder + "/monitor.log");
  const nlohmann::json summary = ReadJson(folder + "/log/summary.json");
  EXPECT_EQ(summary["samples"], 0) << ReadFile(folder + "/monitor.log");
  EXPECT_EQ(summary["finished"], true);
  EXPECT_EQ(summary["cycle_samples"], 300);  // Wood-Berry's 900-min cycle of 3-min samples
  EXPECT_EQ(summary["loop_id"], "loop1");
}

// A plant that skips samples never brings --samples N in: the end of its run ends the monitor,
// which says how many samples it got and exports them.
TEST(MonitorCliTest, WithSamplesMissingTheEndOfThePlantsRunEndsItAndSaysHowMany) {
  const std::string folder = TestFolder("cli_run_ends");
  const std::string loop = TestLoopId("cli-ends");
  const std::string db = folder + "/log.sqlite";
  Publisher publisher(TestDomain());
  ChildProcess monitor(
      {MonitorBinary(), "--config", Scenario(), "--domain", std::to_string(TestDomain()),
       "--loop-id", loop, "--samples", "10", "--cycle-samples", "4", "--db", db, "--out",
       folder + "/out", "--view", "plain", "--no-plots"},
      folder + "/monitor.log");
  ASSERT_TRUE(publisher.WaitForMonitor(15s)) << ReadFile(folder + "/monitor.log");
  const std::vector<std::uint64_t> sent{0, 1, 2, 4, 6, 9};  // 3, 5, 7 and 8 never come
  for (std::size_t i = 0; i < sent.size(); ++i) {
    publisher.Publish(loop, sent[i]);
    const auto recorded = static_cast<std::int64_t>(i + 1);
    ASSERT_TRUE(WaitUntil([&] { return Rows(db, "controller_status") == recorded; }, 20000ms))
        << "sample " << sent[i];
  }
  ASSERT_TRUE(publisher.disturbance.Dispose(MakeDisturbance(loop, 0)));
  ASSERT_TRUE(publisher.measurement.Dispose(MakeMeasurement(loop, 0)));
  ASSERT_EQ(monitor.Wait(30s).value_or(-1), 0) << ReadFile(folder + "/monitor.log");
  const std::string out = ReadFile(folder + "/monitor.log");
  EXPECT_NE(out.find("the plant ended its run with 6 samples recorded, 4 fewer than --samples 10"),
            std::string::npos)
      << out;
  const nlohmann::json summary = ReadJson(folder + "/out/summary.json");
  ASSERT_FALSE(summary.is_discarded()) << out;
  EXPECT_EQ(summary["samples"], 6);
  EXPECT_EQ(summary["finished"], true);
}

TEST(MonitorCliTest, StopsAtSamplesFlushesExportsAndExitsZero) {
  const std::string folder = TestFolder("cli_run");
  const std::string loop = TestLoopId("cli");
  const int n = 4, samples = 12;
  Publisher publisher(TestDomain());
  ChildProcess monitor(
      {MonitorBinary(), "--config", Scenario(), "--domain", std::to_string(TestDomain()),
       "--loop-id", loop, "--samples", std::to_string(samples), "--cycle-samples",
       std::to_string(n), "--db", folder + "/log.sqlite", "--out", folder + "/out", "--view",
       "plain", "--no-plots"},
      folder + "/monitor.log");
  ASSERT_TRUE(publisher.WaitForMonitor(15s)) << ReadFile(folder + "/monitor.log");
  ASSERT_TRUE(publisher.set_point.Write(MakeSetPoint(loop, 0.0, 0.5, 0.25)));
  for (std::uint64_t k = 0; k + 1 < samples; ++k)
    publisher.PublishAndWait(loop, k, folder + "/log.sqlite");
  publisher.Publish(loop, samples - 1);  // the monitor may stop and export at once
  ASSERT_EQ(monitor.Wait(30s).value_or(-1), 0) << ReadFile(folder + "/monitor.log");

  const std::string out = ReadFile(folder + "/monitor.log");
  EXPECT_NE(out.find("database: " + folder + "/log.sqlite"), std::string::npos) << out;
  EXPECT_NE(out.find("summary: " + folder + "/out/summary.json"), std::string::npos) << out;
  EXPECT_EQ(Rows(folder + "/log.sqlite", "measurement"), samples);
  EXPECT_EQ(Rows(folder + "/log.sqlite", "cycle_ise"), samples / n);

  const nlohmann::json summary = ReadJson(folder + "/out/summary.json");
  ASSERT_FALSE(summary.is_discarded()) << out;
  EXPECT_EQ(summary["loop_id"], loop);
  EXPECT_EQ(summary["samples"], samples);
  EXPECT_EQ(summary["rejected"], 0);
  EXPECT_EQ(summary["finished"], true);
  EXPECT_EQ(summary["outputs"], nlohmann::json::array({"x_D", "x_B"}));
  const double sample_time = summary["sample_time"].get<double>();
  EXPECT_EQ(sample_time, 3.0);  // Wood-Berry's
  metrics::CycleAccumulator reference(2, 2, sample_time);
  ASSERT_EQ(summary["ise_per_cycle"].size(), static_cast<std::size_t>(samples / n));
  for (int c = 0; c < samples / n; ++c) {
    reference.Reset();
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::uint64_t>(c * n + i);
      reference.Add(dds::FromWire(MakeMeasurement(loop, k).values()),
                    dds::FromWire(MakeStatus(loop, k).setpoint()),
                    dds::FromWire(MakeStatus(loop, k).delta_u_disturbance()));
    }
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(summary["ise_per_cycle"][static_cast<std::size_t>(c)][static_cast<std::size_t>(i)]
                    .get<double>(),
                reference.Stats().ise(i));  // exact through JSON
    }
  }

  // --export again, elsewhere, without DDS or a scenario: the same numbers.
  ASSERT_EQ(
      RunMonitor({"--export", folder + "/log.sqlite", "--out", folder + "/again", "--no-plots"},
                 folder + "/export.log"),
      0)
      << ReadFile(folder + "/export.log");
  const nlohmann::json again = ReadJson(folder + "/again/summary.json");
  EXPECT_EQ(again["ise_per_cycle"], summary["ise_per_cycle"]);
  EXPECT_EQ(again["samples"], samples);

  // With the plots and a reference (this run's own summary stands in for a DMC-alone one):
  // the units came from the scenario's plant file through the log, the reference through
  // the option.
  ASSERT_EQ(RunMonitor({"--export", folder + "/log.sqlite", "--out", folder + "/plots",
                        "--dmc-alone-summary", folder + "/out/summary.json"},
                       folder + "/plots.log"),
            0)
      << ReadFile(folder + "/plots.log");
  EXPECT_NE(ReadFile(folder + "/plots/cvs.png.gp").find("set ylabel 'x_D [mol%]'"),
            std::string::npos);
  EXPECT_NE(ReadFile(folder + "/plots/mvs.png.gp").find("set ylabel 'reflux [lb/min]'"),
            std::string::npos);
  const std::string ise_script = ReadFile(folder + "/plots/ise_per_cycle.png.gp");
  EXPECT_NE(ise_script.find("'ise_dmc_alone.csv'"), std::string::npos) << ise_script;
  const std::string reference_csv = ReadFile(folder + "/plots/ise_dmc_alone.csv");
  EXPECT_EQ(std::count(reference_csv.begin(), reference_csv.end(), '\n'), 1 + samples / n)
      << reference_csv;
  // A reference that is not there is refused before anything is written.
  EXPECT_NE(RunMonitor({"--export", folder + "/log.sqlite", "--out", folder + "/none",
                        "--dmc-alone-summary", folder + "/missing.json"},
                       folder + "/none.log"),
            0);
  EXPECT_FALSE(std::filesystem::exists(folder + "/none"));
}

TEST(MonitorCliTest, AMonitorKilledWithMinus9LeavesEverySampleUpToTheKill) {
  const std::string folder = TestFolder("cli_kill");
  const std::string loop = TestLoopId("kill");
  const std::string db = folder + "/log.sqlite";
  Publisher publisher(TestDomain());
  ChildProcess monitor(
      {MonitorBinary(), "--config", Scenario(), "--domain", std::to_string(TestDomain()),
       "--loop-id", loop, "--cycle-samples", "4", "--db", db, "--view", "none", "--udp"},
      folder + "/monitor.log");
  ASSERT_TRUE(publisher.WaitForMonitor(15s)) << ReadFile(folder + "/monitor.log");
  for (std::uint64_t k = 0; k < 30; ++k) publisher.PublishAndWait(loop, k, db);
  // Every sample sent is in the database: kill it.
  EXPECT_EQ(monitor.Kill(), 128 + 9);

  const SampleLogContents contents = ReadSampleLog(db);
  EXPECT_EQ(contents.meta_rows.count("finished_at"), 0u);
  std::uint64_t measurements = 0;
  for (const LogRecord& r : contents.records) {
    measurements += std::holds_alternative<neurodmc::Measurement>(r.item) ? 1 : 0;
  }
  EXPECT_EQ(measurements, 30u);
  EXPECT_EQ(Rows(db, "cycle_ise"), 7);
  // The cut-short log still exports.
  ASSERT_EQ(RunMonitor({"--export", db, "--no-plots"}, folder + "/export.log"), 0)
      << ReadFile(folder + "/export.log");
  const nlohmann::json summary = ReadJson(folder + "/log/summary.json");
  EXPECT_EQ(summary["finished"], false);
  EXPECT_EQ(summary["samples"], 30);
  EXPECT_EQ(summary["ise_per_cycle"].size(), 7u);
}

}  // namespace
}  // namespace neurodmc::monitor
