#include "tools/monitor/log_export.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/monitor/monitor_test_support.h"
#include "tools/monitor/monitor.h"

namespace neurodmc::monitor {
namespace {

using testing::MakeControlAction;
using testing::MakeDisturbance;
using testing::MakeMeasurement;
using testing::MakeSetPoint;
using testing::MakeStatus;
using testing::SmallMeta;
using testing::SmallShape;
using testing::TestFolder;

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// Records `samples` samples of each loop (sample 3's action missing) and returns the
// cycles the live monitor computed for the first loop. Without units: as a log written
// before the units were recorded.
std::vector<CycleResult> Record(const std::string& path, const std::vector<std::string>& loops,
                                bool all_loops, std::uint64_t samples, bool with_units = true) {
  LogMeta meta = SmallMeta(loops[0], all_loops);
  if (!with_units) meta.units = {};
  SampleLog log(path, meta);
  Monitor monitor({loops[0], all_loops, SmallShape(4)}, &log);
  for (const std::string& loop : loops) monitor.Receive(MakeSetPoint(loop, 0.0, 0.5, 0.25));
  for (std::uint64_t k = 0; k < samples; ++k) {
    for (const std::string& loop : loops) {
      monitor.Receive(MakeDisturbance(loop, k));
      monitor.Receive(MakeMeasurement(loop, k));
      if (k != 3) monitor.Receive(MakeControlAction(loop, k));
      neurodmc::ControllerStatus s = MakeStatus(loop, k);
      s.rejected(k / 4);
      // The learning watch: S at its bound in samples 4 to 7, learning worse in sample 9.
      s.network_output_scale({0.3, 1.0 / 3.0});
      s.network_input_scale({0.5});
      s.network_output_at_bound({false, k >= 4 && k < 8});
      s.learning_warnings((k >= 4 && k < 8 ? 1u : 0u) | (k == 9 ? 2u : 0u));
      monitor.Receive(s);
    }
  }
  monitor.Finish();
  return monitor.Cycles(loops[0]);
}

TEST(LogExportTest, WritesTheJoinedSeriesTheIsePerCycleAndTheSummary) {
  const std::string folder = TestFolder("export");
  const std::string db = folder + "/loop.sqlite";
  const std::vector<CycleResult> live = Record(db, {"loop-a"}, false, 10);
  ASSERT_EQ(live.size(), 2u);

  ExportOptions options;
  options.out_dir = folder + "/out";
  options.plots = false;
  const ExportResult result = ExportSampleLog(db, options);
  ASSERT_EQ(result.loops.size(), 1u);
  const LoopExport& loop = result.loops[0];
  EXPECT_EQ(loop.folder, folder + "/out");
  EXPECT_EQ(result.summary_json, folder + "/out/summary.json");

  const auto trace = ReadLines(loop.trace_csv);
  ASSERT_EQ(trace.size(), 11u);  // header + 10 samples
  EXPECT_EQ(trace[0],
            "seq,time,y:x_d,y:x_b,r:x_d,r:x_b,d:F,u:R,u:S,u_dmc:R,u_dmc:S,u_network:R,"
            "u_network:S,delta_u_model:R,delta_u_model:S,delta_u_disturbance:R,"
            "delta_u_disturbance:S,d_hat:x_d,d_hat:x_b,accepted,in_ise,cv_state:x_d,"
            "cv_state:x_b");
  const auto row = Split(trace[2]);  // sample 1
  ASSERT_EQ(row.size(), 23u) << trace[2];
  EXPECT_EQ(row[21] + row[22], "00");
  EXPECT_EQ(Split(trace[5])[22], "1");  // sample 4: x_b predicted
  EXPECT_EQ(row[0], "1");
  EXPECT_EQ(std::strtod(row[1].c_str(), nullptr), 3.0);
  EXPECT_EQ(std::strtod(row[2].c_str(), nullptr), testing::Awkward(1, 0));  // exact
  EXPECT_EQ(std::strtod(row[3].c_str(), nullptr), testing::Awkward(1, 1));
  EXPECT_EQ(std::strtod(row[4].c_str(), nullptr), testing::SetPointAt(1)[0]);
  EXPECT_EQ(std::strtod(row[6].c_str(), nullptr), -0.25);
  EXPECT_EQ(std::strtod(row[11].c_str(), nullptr), 1.0 / 7.0);
  EXPECT_EQ(std::strtod(row[16].c_str(), nullptr), testing::DeltaUdAt(1)[1]);
  EXPECT_EQ(row[19], "1");
  EXPECT_EQ(row[20], "1");
  const auto missing_action = Split(trace[4]);  // sample 3: u, u_dmc, u_network are empty
  ASSERT_EQ(missing_action.size(), 23u) << trace[4];
  for (int i = 7; i < 13; ++i) EXPECT_EQ(missing_action[static_cast<std::size_t>(i)], "") << i;
  EXPECT_NE(missing_action[13], "");

  const auto ise = ReadLines(loop.ise_csv);
  ASSERT_EQ(ise.size(), 3u);
  EXPECT_EQ(ise[0], "cycle,first_seq,ise:x_d,ise:x_b,total");
  const auto cycle2 = Split(ise[2]);
  EXPECT_EQ(cycle2[0], "2");
  EXPECT_EQ(cycle2[1], "4");
  EXPECT_EQ(std::strtod(cycle2[2].c_str(), nullptr), live[1].stats.ise(0));

  const nlohmann::json summary = ReadJson(result.summary_json);
  EXPECT_EQ(summary["loop_id"], "loop-a");
  EXPECT_EQ(summary["samples"], 10);
  EXPECT_EQ(summary["rejected"], 2);  // the controller's counter in the last status
  EXPECT_EQ(summary["late"], 0);
  EXPECT_EQ(summary["cycle_samples"], 4);
  EXPECT_EQ(summary["cycles"], nlohmann::json::array({1, 2}));
  EXPECT_EQ(summary["finished"], true);
  // The learning warnings seen (joined samples each), the MVs at their bound, the scales,
  // through the log and back (the last read exactly).
  EXPECT_EQ(summary["learning_warnings"],
            nlohmann::json({{"output_at_bound", 4}, {"learning_worsens", 1}}));
  EXPECT_EQ(summary["output_at_bound_mvs"], nlohmann::json::array({"S"}));
  ASSERT_EQ(summary["network_output_scale"].size(), 2u);
  EXPECT_EQ(summary["network_output_scale"][1].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(summary["network_input_scale"], nlohmann::json::array({0.5}));
  ASSERT_EQ(summary["ise_per_cycle"].size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    ASSERT_EQ(summary["ise_per_cycle"][c].size(), 2u);
    for (int i = 0; i < 2; ++i) {
      // The JSON numbers read back to the live monitor's doubles, bit for bit.
      EXPECT_EQ(summary["ise_per_cycle"][c][static_cast<std::size_t>(i)].get<double>(),
                live[c].stats.ise(i));
    }
  }
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(loop.cycles[c].stats.ise, live[c].stats.ise);
    EXPECT_EQ(loop.cycles[c].stats.dud_rms, live[c].stats.dud_rms);
  }
}

TEST(LogExportTest, AllLoopsGoIntoAFolderEachAndOneLoopCanBePicked) {
  const std::string folder = TestFolder("export_all");
  const std::string db = folder + "/all.sqlite";
  Record(db, {"a/loop", "b-loop"}, true, 8);

  ExportOptions options;
  options.out_dir = folder + "/out";
  options.plots = false;
  const ExportResult all = ExportSampleLog(db, options);
  ASSERT_EQ(all.loops.size(), 2u);
  EXPECT_EQ(all.loops[0].folder, folder + "/out/a_loop");
  EXPECT_EQ(all.loops[1].folder, folder + "/out/b-loop");
  const nlohmann::json summary = ReadJson(all.summary_json);
  ASSERT_EQ(summary["loops"].size(), 2u);
  EXPECT_EQ(summary["loops"][1]["loop_id"], "b-loop");
  EXPECT_EQ(summary["loops"][1]["samples"], 8);
  EXPECT_TRUE(std::filesystem::exists(folder + "/out/a_loop/summary.json"));

  options.out_dir = folder + "/one";
  options.loop_id = "b-loop";
  options.cycle_samples = 2;  // another cycle length than recorded
  const ExportResult one = ExportSampleLog(db, options);
  ASSERT_EQ(one.loops.size(), 1u);
  const nlohmann::json b = ReadJson(folder + "/one/summary.json");
  EXPECT_EQ(b["loop_id"], "b-loop");
  EXPECT_EQ(b["cycle_samples"], 2);
  EXPECT_EQ(b["cycles"].size(), 4u);
  EXPECT_EQ(ReadLines(folder + "/one/trace.csv").size(), 9u);
}

TEST(LogExportTest, DrawsThePlotsWhenGnuplotIsThere) {
  if (std::system("gnuplot --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  const std::string folder = TestFolder("plots");
  Record(folder + "/loop.sqlite", {"loop-a"}, false, 12);
  ExportOptions options;
  options.out_dir = folder + "/out";
  const ExportResult result = ExportSampleLog(folder + "/loop.sqlite", options);
  ASSERT_EQ(result.loops[0].plots.size(), 3u);
  for (const char* png : {"cvs.png", "mvs.png", "ise_per_cycle.png"}) {
    EXPECT_GT(std::filesystem::file_size(folder + "/out/" + png), 1000u) << png;
  }
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A gnuplot script written by RenderFigure, cut into its panels: each from its "set ylabel"
// line to its "plot" line.
std::vector<std::string> Panels(const std::string& script) {
  std::vector<std::string> panels;
  std::size_t at = script.find("set ylabel ");
  while (at != std::string::npos) {
    const std::size_t next = script.find("set ylabel ", at + 1);
    panels.push_back(script.substr(at, next == std::string::npos ? next : next - at));
    at = next;
  }
  return panels;
}

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The scripts are written whether gnuplot is there or not, so these tests need no gnuplot.
TEST(LogExportTest, PlotsCarryTheUnitsAndPutTheDeviationsAndTheDisturbanceOnPanelsOfTheirOwn) {
  const std::string folder = TestFolder("plot_scripts");
  Record(folder + "/loop.sqlite", {"loop-a"}, false, 12);
  ExportOptions options;
  options.out_dir = folder + "/out";
  ExportSampleLog(folder + "/loop.sqlite", options);

  const std::string cvs_script = ReadText(folder + "/out/cvs.png.gp");
  EXPECT_TRUE(Has(cvs_script, "set xlabel 'time [min]'")) << cvs_script;
  const auto cvs = Panels(cvs_script);
  // x_d, x_b, their states (x_b was predicted in sample 4), then the disturbance F.
  ASSERT_EQ(cvs.size(), 4u) << cvs_script;
  EXPECT_TRUE(Has(cvs[0], "set ylabel 'x_d [mol%]'")) << cvs[0];
  EXPECT_TRUE(Has(cvs[1], "set ylabel 'x_b [mol%]'")) << cvs[1];
  EXPECT_TRUE(Has(cvs[2], "set ylabel 'CV state")) << cvs[2];
  EXPECT_TRUE(Has(cvs[3], "set ylabel 'F [lb/min]'")) << cvs[3];
  EXPECT_TRUE(Has(cvs[3], "using 2:(valid(7) ? column(7)")) << cvs[3];  // trace.csv's d:F

  // Per MV: the absolute U alone, then its deviations U_c and U_n.
  const auto mvs = Panels(ReadText(folder + "/out/mvs.png.gp"));
  ASSERT_EQ(mvs.size(), 4u);
  EXPECT_TRUE(Has(mvs[0], "set ylabel 'R [lb/min]'")) << mvs[0];
  EXPECT_TRUE(Has(mvs[0], "title 'U'")) << mvs[0];
  EXPECT_FALSE(Has(mvs[0], "U_c")) << mvs[0];
  EXPECT_FALSE(Has(mvs[0], "U_n")) << mvs[0];
  EXPECT_TRUE(Has(mvs[1], "set ylabel 'R deviation [lb/min]'")) << mvs[1];
  EXPECT_TRUE(Has(mvs[1], "title 'U_c (DMC)'")) << mvs[1];
  EXPECT_TRUE(Has(mvs[1], "title 'U_n (network)'")) << mvs[1];
  EXPECT_FALSE(Has(mvs[1], "title 'U'")) << mvs[1];
  EXPECT_TRUE(Has(mvs[2], "set ylabel 'S [lb/min]'")) << mvs[2];
  EXPECT_TRUE(Has(mvs[3], "set ylabel 'S deviation [lb/min]'")) << mvs[3];

  // ISE = T · Σ e²: the CV's unit squared times the time unit; no reference, no such line.
  const std::string ise_script = ReadText(folder + "/out/ise_per_cycle.png.gp");
  const auto ise = Panels(ise_script);
  ASSERT_EQ(ise.size(), 2u);
  EXPECT_TRUE(Has(ise[0], "set ylabel 'ISE x_d [(mol%)^2 min]'")) << ise[0];
  EXPECT_FALSE(Has(ise_script, "DMC alone")) << ise_script;
  EXPECT_FALSE(std::filesystem::exists(folder + "/out/ise_dmc_alone.csv"));
}

TEST(LogExportTest, ALogWithoutUnitsGetsTheNamesAlone) {
  const std::string folder = TestFolder("plot_no_units");
  Record(folder + "/loop.sqlite", {"loop-a"}, false, 8, /*with_units=*/false);
  ExportOptions options;
  options.out_dir = folder + "/out";
  ExportSampleLog(folder + "/loop.sqlite", options);
  const auto cvs = Panels(ReadText(folder + "/out/cvs.png.gp"));
  ASSERT_EQ(cvs.size(), 4u);
  EXPECT_TRUE(Has(cvs[0], "set ylabel 'x_d'\n")) << cvs[0];
  EXPECT_TRUE(Has(cvs[3], "set ylabel 'F'\n")) << cvs[3];
}

TEST(LogExportTest, ADmcAloneSummaryIsTheReferenceLineOfTheIsePlot) {
  const std::string folder = TestFolder("plot_reference");
  Record(folder + "/loop.sqlite", {"loop-a"}, false, 12);
  // As a DMC-alone run's export of several loops writes it: the loop of the same id is taken.
  const std::string reference = folder + "/dmc_alone_summary.json";
  {
    std::ofstream out(reference);
    out << R"({"loops": [{"loop_id": "other", "cycles": [1], "ise_per_cycle": [[9, 9]]},
                         {"loop_id": "loop-a", "cycles": [1, 2, 3],
                          "ise_per_cycle": [[0.5, 0.25], [0.5, 0.125], [0.5, 0.0625]]}]})";
  }
  ExportOptions options;
  options.out_dir = folder + "/out";
  options.dmc_alone_summary = reference;
  const ExportResult result = ExportSampleLog(folder + "/loop.sqlite", options);
  EXPECT_EQ(result.loops[0].summary["dmc_alone_summary"], reference);

  const auto csv = ReadLines(folder + "/out/ise_dmc_alone.csv");
  EXPECT_EQ(csv, (std::vector<std::string>{"cycle,ise:x_d,ise:x_b", "1,0.5,0.25", "2,0.5,0.125",
                                           "3,0.5,0.0625"}));
  const auto ise = Panels(ReadText(folder + "/out/ise_per_cycle.png.gp"));
  ASSERT_EQ(ise.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const std::string& panel = ise[static_cast<std::size_t>(i)];
    const std::string column = std::to_string(2 + i);
    EXPECT_TRUE(Has(panel, "'ise_dmc_alone.csv' skip 1 using 1:(valid(" + column + ")")) << panel;
    EXPECT_TRUE(Has(panel, "title 'DMC alone'")) << panel;
    EXPECT_TRUE(Has(panel, "'ise_per_cycle.csv' skip 1 using 1:(valid(" + std::to_string(3 + i)))
        << panel;
  }
}

TEST(LogExportTest, ADmcAloneSummaryOfAnotherShapeIsRefused) {
  const std::string folder = TestFolder("plot_bad_reference");
  Record(folder + "/loop.sqlite", {"loop-a"}, false, 8);
  const std::string reference = folder + "/three_cvs.json";
  {
    std::ofstream out(reference);
    out << R"({"loop_id": "loop-a", "cycles": [1], "ise_per_cycle": [[1, 2, 3]]})";
  }
  ExportOptions options;
  options.out_dir = folder + "/out";
  options.plots = false;
  options.dmc_alone_summary = reference;
  EXPECT_THROW(ExportSampleLog(folder + "/loop.sqlite", options), std::runtime_error);
  options.dmc_alone_summary = folder + "/missing.json";
  EXPECT_THROW(ExportSampleLog(folder + "/loop.sqlite", options), std::runtime_error);
}

TEST(LogExportTest, SafeFileNames) {
  EXPECT_EQ(SafeFileName("loop1"), "loop1");
  EXPECT_EQ(SafeFileName("a/b c"), "a_b_c");
  EXPECT_EQ(SafeFileName(".."), "_");
  EXPECT_EQ(SafeFileName(""), "_");
}

}  // namespace
}  // namespace neurodmc::monitor
