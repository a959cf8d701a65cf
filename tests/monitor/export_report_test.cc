#include "tools/monitor/export_report.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/monitor/monitor_test_support.h"

namespace neurodmc::monitor {
namespace {

using testing::MakeControlAction;
using testing::MakeDisturbance;
using testing::MakeMeasurement;
using testing::MakeStatus;
using testing::SmallShape;

CycleResult Cycle(std::uint64_t number, double ise0, double ise1) {
  CycleResult c;
  c.cycle = number;
  c.first_sequence = 4 * (number - 1);
  c.stats.ise = Eigen::Vector2d(ise0, ise1);
  c.stats.dud_rms = Eigen::Vector2d(0.0, 0.0);
  return c;
}

LoopExport Loop(const std::string& id, int cycles) {
  LoopExport loop;
  loop.loop_id = id;
  loop.trace_csv = id + "/trace.csv";
  loop.ise_csv = id + "/ise_per_cycle.csv";
  loop.summary_json = id + "/summary.json";
  loop.summary = {{"samples", 4 * cycles}, {"rejected", 1},     {"late", 2}, {"held", 3},
                  {"overridden", 0},       {"cycle_samples", 4}};
  for (int i = 1; i <= cycles; ++i) loop.cycles.push_back(Cycle(i, 0.5 * i, 0.25));
  return loop;
}

TEST(ExportReportTest, ListsTheFilesTheCountsAndTheIseOfOneLoop) {
  ExportResult result;
  result.loops.push_back(Loop("a", 2));
  result.loops[0].plots = {"a/cvs.png", "a/mvs.png"};
  result.summary_json = "out/summary.json";
  EXPECT_EQ(ExportReport(result, "log.sqlite"),
            "database: log.sqlite\n"
            "loop 'a':\n"
            "  csv:     a/trace.csv\n"
            "           a/ise_per_cycle.csv\n"
            "  plots:   a/cvs.png\n"
            "           a/mvs.png\n"
            "  summary: a/summary.json\n"
            "  samples 8, rejected 1, late 2, held 3, overridden 0, 2 complete cycles of 4 "
            "samples\n"
            "    cycle 1: 0.5 0.25  (total 0.75)\n"
            "    cycle 2: 1 0.25  (total 1.25)\n");
}

// Never in silence: the warnings seen, with the MVs at their bound, and the learner's
// scales; a network without warnings says so.
TEST(ExportReportTest, SaysWhichLearningWarningsWereSeenAndTheScales) {
  ExportResult result;
  result.loops.push_back(Loop("a", 1));
  nlohmann::ordered_json& summary = result.loops[0].summary;
  summary["learning_warnings"] = {{"output_at_bound", 870}, {"learning_worsens", 0}};
  summary["output_at_bound_mvs"] = {"reflux"};
  summary["network_output_scale"] = {0.5, 0.3};
  summary["network_input_scale"] = {0.25};
  const std::string report = ExportReport(result, "log.sqlite");
  EXPECT_NE(report.find("  learning warnings: WARNING output_at_bound in 870 samples (MVs "
                        "reflux)\n  network scales: output [0.5,0.3], input [0.25]\n"),
            std::string::npos)
      << report;
  summary["learning_warnings"]["output_at_bound"] = 0;
  EXPECT_NE(ExportReport(result, "log.sqlite").find("  learning warnings: none\n"),
            std::string::npos);
  summary["rollbacks"] = 1;
  EXPECT_NE(ExportReport(result, "log.sqlite")
                .find("  learning warnings: none; the learning supervisor rolled the weights back "
                      "1 time(s)\n"),
            std::string::npos);
}

TEST(ExportReportTest, ShowsTheLastTenCyclesAndTheSummaryOfSeveralLoops) {
  ExportResult result;
  result.loops.push_back(Loop("a", 12));
  result.loops.push_back(Loop("b", 0));
  result.summary_json = "out/summary.json";
  const std::string report = ExportReport(result, "all.sqlite");
  EXPECT_NE(report.find("  ISE per cycle (the last 10):\n    cycle 3: 1.5 0.25"), std::string::npos)
      << report;
  EXPECT_EQ(report.find("    cycle 2:"), std::string::npos) << report;
  EXPECT_NE(report.find("    cycle 12: 6 0.25  (total 6.25)\n"), std::string::npos) << report;
  EXPECT_NE(report.find("loop 'b':\n"), std::string::npos) << report;
  EXPECT_NE(report.find("  plots:   none\n"), std::string::npos) << report;
  EXPECT_NE(report.find("0 complete cycles of 4 samples\n"), std::string::npos) << report;
  EXPECT_EQ(report.substr(report.size() - 26), "summary: out/summary.json\n");
}

TEST(ExportReportTest, SameCyclesMeansTheSameNumbersBitForBit) {
  const std::vector<CycleResult> a{Cycle(1, 0.1, 0.2), Cycle(2, 0.3, 0.4)};
  EXPECT_TRUE(SameCycles(a, a));
  EXPECT_FALSE(SameCycles(a, {Cycle(1, 0.1, 0.2)}));
  std::vector<CycleResult> renumbered = a;
  renumbered[1].cycle = 3;
  EXPECT_FALSE(SameCycles(a, renumbered));
  std::vector<CycleResult> nudged = a;
  nudged[1].stats.ise(1) = std::nextafter(0.4, 1.0);
  EXPECT_FALSE(SameCycles(a, nudged));
}

TEST(ExportReportTest, NamesTheLoopsWhoseReplayDiffersFromTheLiveRun) {
  Monitor live({"a", false, SmallShape(4)}, nullptr);
  for (std::uint64_t k = 0; k < 8; ++k) {
    live.Receive(MakeDisturbance("a", k));
    live.Receive(MakeMeasurement("a", k));
    live.Receive(MakeControlAction("a", k));
    live.Receive(MakeStatus("a", k));
  }
  live.Finish();
  ExportResult result;
  result.loops.push_back(Loop("a", 0));
  result.loops[0].cycles = live.Cycles("a");
  ASSERT_EQ(result.loops[0].cycles.size(), 2u);
  EXPECT_TRUE(CheckReplayAgainstLive(result, live).empty());
  result.loops[0].cycles[1].stats.ise(0) *= 1.0 + 1e-15;
  result.loops.push_back(Loop("unknown", 1));  // the live monitor had no such loop
  EXPECT_EQ(CheckReplayAgainstLive(result, live), (std::vector<std::string>{"a", "unknown"}));
}

}  // namespace
}  // namespace neurodmc::monitor
