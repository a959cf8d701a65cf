// Runs the real neurodmc-experiment binary, as a user does.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/run_command.h"

namespace {

const std::string kBinary = std::string(NEURODMC_BINARY_DIR) + "/bin/neurodmc-experiment";

neurodmc::testing::CommandResult RunCommand(const std::string& arguments) {
  return neurodmc::testing::RunCommand(kBinary + " " + arguments, /*merge_stderr=*/true);
}

TEST(ExperimentCliTest, AllWritesEveryExperimentToSummary) {
  const std::string out = ::testing::TempDir() + "cli_all";
  const auto run = RunCommand("all --out " + out + " --no-plots --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ifstream in(out + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  for (const char* name :
       {"wb_train", "wb_generalize", "wb_fault", "wb_mismatch", "wb_random", "wo"}) {
    ASSERT_TRUE(summary["experiments"].contains(name)) << name;
    EXPECT_TRUE(summary["experiments"][name].contains("settings")) << name;
  }
  EXPECT_EQ(summary["experiments"]["wb_train"]["dmc_alone_ise"].size(), 2u);
  EXPECT_TRUE(std::ifstream(out + "/report.md").good());
  EXPECT_TRUE(std::ifstream(out + "/wb_train/nn_last_cycle.csv").good());
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The figures' gnuplot scripts (written whether gnuplot is there or not): the plant file's
// units on the axes, the disturbance under the CVs, the DMC-alone line on the ISE plot.
TEST(ExperimentCliTest, TheFiguresCarryTheUnitsTheDisturbanceAndTheDmcAloneLine) {
  const std::string out = ::testing::TempDir() + "cli_figures";
  const auto run = RunCommand("wb-train --cycles 2 --quiet --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string outputs = ReadText(out + "/wb_train/outputs.png.gp");
  EXPECT_NE(outputs.find("set ylabel 'Δx_D [mol%]'"), std::string::npos) << outputs;
  EXPECT_NE(outputs.find("set ylabel 'Δfeed [lb/min]'"), std::string::npos) << outputs;
  EXPECT_NE(outputs.find("set xlabel 'time in the cycle [min]'"), std::string::npos) << outputs;
  const std::string ise = ReadText(out + "/wb_train/fig5_ise_per_cycle.png.gp");
  EXPECT_NE(ise.find("set ylabel 'ISE x_B [(mol%)^2 min]'"), std::string::npos) << ise;
  EXPECT_NE(ise.find("title 'DMC alone'"), std::string::npos) << ise;
  const std::string mvs = ReadText(out + "/wb_train/fig7_uc_vs_un.png.gp");
  EXPECT_NE(mvs.find("set ylabel 'steam deviation [lb/min]'"), std::string::npos) << mvs;
}

// Experiments run side by side by default: one at a time must give the same numbers.
TEST(ExperimentCliTest, RunningSideBySideChangesNoResult) {
  const std::string parallel = ::testing::TempDir() + "cli_jobs2";
  const std::string serial = ::testing::TempDir() + "cli_jobs1";
  const auto two = RunCommand("all --out " + parallel + " --no-plots --quiet --jobs 2");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  const auto one = RunCommand("all --out " + serial + " --no-plots --quiet --jobs 1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const nlohmann::json a = nlohmann::json::parse(std::ifstream(parallel + "/summary.json"));
  const nlohmann::json b = nlohmann::json::parse(std::ifstream(serial + "/summary.json"));
  ASSERT_EQ(a["experiments"].size(), 7u);
  EXPECT_EQ(a["experiments"], b["experiments"]);
}

TEST(ExperimentCliTest, BadScenarioStopsWithFileKeyAndReason) {
  const std::string path = ::testing::TempDir() + "cli_bad.yaml";
  std::ifstream in(std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/wood_berry.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string from = "prediction_horizon: 40", to = "prediction_horizon: -40";
  text.replace(text.find(from), from.size(), to);
  std::string models = std::string(NEURODMC_SOURCE_DIR) + "/plant";
  for (std::size_t at; (at = text.find("../../plant")) != std::string::npos;) {
    text.replace(at, 11, models);
  }
  std::ofstream(path) << text;
  const auto run = RunCommand("wb-train --quiet --no-plots --out " + ::testing::TempDir() +
                              "cli_bad_out --scenario " + path);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("cli_bad.yaml: key 'dmc.prediction_horizon': must be a positive"),
            std::string::npos)
      << run.output;
}

TEST(ExperimentCliTest, UnknownSubcommandIsAnError) {
  const auto run = RunCommand("wb-everything");
  EXPECT_NE(run.exit_code, 0);
}

}  // namespace
