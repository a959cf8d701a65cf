// neurodmc-replay against the real processes: a lockstep closed loop is recorded by
// neurodmc-monitor (through neurodmc-launch), then played back through a fresh
// neurodmc-controller. Every process is ended by PID; every wait is bounded.
#include <gtest/gtest.h>

#include "tests/integration/process_test_support.h"
#include "tools/monitor/log_reader.h"
#include "tools/monitor/sample_log.h"
#include "tools/replay/log_recording.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;
using process::ChildProcess;

// A lockstep run of `cycles` Wood-Berry cycles recorded into folder/rec/log.sqlite; the
// controller's weights at its exit are in folder/rec/weights.txt.
std::string RecordLockstepRun(const std::string& folder, int cycles) {
  const std::string out = folder + "/rec";
  ChildProcess launch({Binary("neurodmc-launch"), WoodBerryScenario(), "--domain",
                       std::to_string(TestDomain(0)), "--loop-id", TestLoopId("recorded"),
                       "--lockstep", "--cycles", std::to_string(cycles), "--out", out},
                      out + ".launch.log");
  const std::optional<int> code = launch.Wait(120s);
  EXPECT_EQ(code.value_or(launch.Stop()), 0) << ReadFile(out + ".launch.log") +
                                                    ReadFile(out + "/plant.log") +
                                                    ReadFile(out + "/controller.log");
  return out + "/log.sqlite";
}

struct ReplayRun {
  int exit_code = -1;
  std::string log;
  nlohmann::json summary;
};

// neurodmc-replay to its end (bounded), with its output in folder/name.*.
ReplayRun RunReplay(const std::string& folder, const std::string& name,
                    const std::vector<std::string>& args) {
  std::vector<std::string> argv{Binary("neurodmc-replay")};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), {"--out", folder + "/" + name});
  ReplayRun run;
  run.log = folder + "/" + name + ".log";
  ChildProcess replay(argv, run.log);
  const std::optional<int> code = replay.Wait(120s);
  run.exit_code = code ? *code : replay.Stop();
  run.summary = ReadJson(folder + "/" + name + "/summary.json");
  return run;
}

std::size_t RecordedControls(const std::string& db) {
  std::size_t n = 0;
  for (const auto& s : replay::ReadLogRecording(db).samples) n += s.recorded_u ? 1 : 0;
  return n;
}

TEST(ReplayCliTest, LockstepReplayThroughAFreshControllerReproducesTheRecordedControls) {
  const std::string folder = TestFolder("replay_lockstep");
  const int cycles = 2;
  const std::string db = RecordLockstepRun(folder, cycles);
  ASSERT_EQ(RecordedControls(db), 600u);

  // The fresh controller serves another loop id on another domain: the same scenario, so
  // the same initial weights (from the scenario's seed).
  const int domain = TestDomain(1);
  const std::string loop = TestLoopId("replayed");
  const std::string weights = folder + "/replayed_weights.txt";
  ChildProcess controller(
      LoopCommand(domain, loop)("neurodmc-controller", {"--checkpoint", weights}),
      folder + "/controller.log");
  const ReplayRun run = RunReplay(
      folder, "replay",
      {db, "--domain", std::to_string(domain), "--loop-id", loop, "--lockstep", "--expect-match"});
  EXPECT_EQ(controller.Stop(), 0) << ReadFile(folder + "/controller.log");
  ASSERT_EQ(run.exit_code, 0) << ReadFile(run.log) << ReadFile(folder + "/controller.log");

  // Exact, not within 1e-12: the controller is deterministic, it gets the same doubles
  // (the log stores them as round-trip text), the same set point before the same sample,
  // and lockstep leaves no room for timing.
  const nlohmann::json& s = run.summary;
  EXPECT_EQ(s["samples_sent"], 600) << s;
  EXPECT_EQ(s["compared"], 600) << s;
  EXPECT_EQ(s["matched"], 600) << s;
  EXPECT_EQ(s["mismatched"], 0) << s;
  EXPECT_EQ(s["missing"], 0) << s;
  EXPECT_EQ(s["max_abs_diff"].get<double>(), 0.0) << s;
  EXPECT_EQ(s["source_loop"], TestLoopId("recorded"));
  EXPECT_EQ(s["loop_id"], loop);
  EXPECT_TRUE(FileContains(folder + "/replay/comparison.csv", "\n599,1797,"));
  // An independent witness: the network learned the same, so the fresh controller's
  // checkpoint at exit (weights and memory) is the recorded run's, byte for byte but for the
  // loop id in it (and so the checksum of the "end" line, which covers it).
  const auto without_loop_id = [](std::string text) {
    const std::size_t at = text.find("\nloop ");
    if (at != std::string::npos) text.erase(at, text.find('\n', at + 1) - at);
    const std::size_t end = text.rfind("\nend ");
    if (end != std::string::npos) text.erase(end + 4);
    return text;
  };
  const std::string recorded_weights = ReadFile(folder + "/rec/weights.txt");
  ASSERT_FALSE(recorded_weights.empty());
  EXPECT_EQ(without_loop_id(ReadFile(weights)), without_loop_id(recorded_weights));
}

TEST(ReplayCliTest, AnotherControllerIsReportedAsAMismatchAndFailsExpectMatch) {
  const std::string folder = TestFolder("replay_mismatch");
  const std::string db = RecordLockstepRun(folder, 1);
  const int domain = TestDomain(1);
  const std::string loop = TestLoopId("dmc");
  // Plain DMC, without the network: other controls from the first sample on.
  ChildProcess controller(LoopCommand(domain, loop)("neurodmc-controller", {"--kind", "dmc"}),
                          folder + "/controller.log");
  const ReplayRun run =
      RunReplay(folder, "replay",
                {db, "--domain", std::to_string(domain), "--loop-id", loop, "--lockstep", "--to",
                 "49", "--tolerance", "1e-9", "--expect-match"});
  controller.Stop();
  EXPECT_EQ(run.exit_code, 1) << ReadFile(run.log);
  EXPECT_TRUE(FileContains(run.log, "the replayed controls differ from the recorded ones"));
  const nlohmann::json& s = run.summary;
  EXPECT_EQ(s["samples_sent"], 50) << s;
  EXPECT_EQ(s["compared"], 50) << s;
  EXPECT_GT(s["mismatched"].get<int>(), 0) << s;
  EXPECT_GT(s["max_abs_diff"].get<double>(), 1e-9) << s;
}

TEST(ReplayCliTest, PacedReplayDeliversEverySampleInOrder) {
  const std::string folder = TestFolder("replay_paced");
  const std::string db = RecordLockstepRun(folder, 1);
  const int domain = TestDomain(1);
  const std::string loop = TestLoopId("paced");
  const LoopCommand command(domain, loop);
  // A second monitor records what the replay puts on the wire.
  const std::string second = folder + "/replayed.sqlite";
  ChildProcess monitor(command("neurodmc-monitor", {"--db", second, "--samples", "100", "--view",
                                                    "none", "--no-plots", "--linger", "1"}),
                       folder + "/monitor.log");
  ChildProcess controller(command("neurodmc-controller"), folder + "/controller.log");
  // 3-min samples at ×36000: 5 ms apart, 100 of them (sequence 100 to 199).
  const ReplayRun run =
      RunReplay(folder, "replay",
                {db, "--domain", std::to_string(domain), "--loop-id", loop, "--speed", "36000",
                 "--from", "100", "--to", "199", "--wait-readers", "2"});
  ASSERT_EQ(run.exit_code, 0) << ReadFile(run.log);
  EXPECT_EQ(run.summary["samples_sent"], 100) << run.summary;
  EXPECT_EQ(run.summary["mode"], "paced");
  const std::optional<int> monitor_code = monitor.Wait(30s);
  EXPECT_EQ(monitor_code.value_or(monitor.Stop()), 0) << ReadFile(folder + "/monitor.log");
  controller.Stop();

  // What the monitor got, in its arrival order: sequence 100..199, each once, in order, with
  // the recorded values bit for bit. (An unanswered sample is offered again, so a repeat of
  // the sample just before is allowed; the replay counts the answers to those.)
  const replay::Recording original = replay::ReadLogRecording(db);
  const monitor::SampleLogContents got = monitor::ReadSampleLog(second, loop);
  std::vector<const neurodmc::Measurement*> measurements;
  for (const monitor::LogRecord& record : got.records) {
    const auto* m = std::get_if<neurodmc::Measurement>(&record.item);
    if (m == nullptr) continue;
    if (!measurements.empty() && m->sequence_number() == measurements.back()->sequence_number()) {
      EXPECT_EQ(m->values(), measurements.back()->values()) << "a repeat of another value";
      continue;
    }
    measurements.push_back(m);
  }
  ASSERT_EQ(measurements.size(), 100u);
  for (std::size_t i = 0; i < measurements.size(); ++i) {
    const replay::ReplaySample& recorded = original.samples.at(100 + i);
    ASSERT_EQ(measurements[i]->sequence_number(), 100 + i) << "arrival " << i;
    EXPECT_EQ(measurements[i]->sample_time(), recorded.sample_time);
    EXPECT_EQ(measurements[i]->values(), recorded.measurement) << "sample " << 100 + i;
  }
}

TEST(ReplayCliTest, BadInputIsAOneLineErrorWithExitCode2) {
  const std::string folder = TestFolder("replay_bad");
  const std::string domain = std::to_string(TestDomain(2));
  auto replay = [&](const std::string& name, std::vector<std::string> args) {
    args.insert(args.end(), {"--domain", domain, "--discovery-timeout", "1"});
    return RunReplay(folder, name, args);
  };
  const ReplayRun missing = replay("missing", {folder + "/missing.sqlite", "--lockstep"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(FileContains(missing.log, "missing.sqlite: no such file")) << ReadFile(missing.log);

  const std::string empty = folder + "/empty.sqlite";
  {
    monitor::LogMeta meta;
    meta.loop_id = "loop1";
    meta.shape = {2, 2, 1, 3.0, 300};
    meta.time_unit = "min";
    monitor::SampleLog log(empty, meta);
  }
  const ReplayRun no_samples = replay("empty", {empty, "--lockstep"});
  EXPECT_EQ(no_samples.exit_code, 2);
  EXPECT_TRUE(FileContains(no_samples.log, "no measurement of loop 'loop1'"))
      << ReadFile(no_samples.log);

  // A log with samples, but not of the loop asked for.
  const std::string one = folder + "/one.sqlite";
  {
    monitor::LogMeta meta;
    meta.loop_id = "loop1";
    meta.shape = {1, 1, 0, 3.0, 300};
    meta.time_unit = "min";
    monitor::SampleLog log(one, meta);
    neurodmc::Measurement m;
    m.loop_id("loop1");
    m.values({1.0});
    log.Append(m);
  }
  const ReplayRun wrong_loop = replay("wrong_loop", {one, "--source-loop", "loop9", "--lockstep"});
  EXPECT_EQ(wrong_loop.exit_code, 2);
  EXPECT_TRUE(FileContains(wrong_loop.log, "loop 'loop9' is not in the log (it holds 'loop1')"))
      << ReadFile(wrong_loop.log);

  // A CSV does not say its time unit: a paced replay needs one.
  const std::string csv = folder + "/rec.csv";
  std::ofstream(csv) << "seq,time,y:a\n0,0,1\n";
  const ReplayRun no_unit = replay("no_unit", {csv});
  EXPECT_EQ(no_unit.exit_code, 2);
  EXPECT_TRUE(FileContains(no_unit.log, "does not say its time unit")) << ReadFile(no_unit.log);

  // Good input but no controller: a timeout, exit 3.
  const ReplayRun alone = replay("alone", {one, "--lockstep"});
  EXPECT_EQ(alone.exit_code, 3);
  EXPECT_TRUE(FileContains(alone.log, "no controller found within 1 s")) << ReadFile(alone.log);
}

}  // namespace
}  // namespace neurodmc::testing
