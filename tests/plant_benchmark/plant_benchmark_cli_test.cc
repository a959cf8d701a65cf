// Runs the real neurodmc-plant-benchmark binary, as a user does.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/run_command.h"

namespace {

const std::string kBinary = std::string(NEURODMC_BINARY_DIR) + "/bin/neurodmc-plant-benchmark";

neurodmc::testing::CommandResult RunBinary(const std::string& arguments) {
  return neurodmc::testing::RunCommand(kBinary + " " + arguments, /*merge_stderr=*/true);
}

int Lines(const std::string& path) {
  std::ifstream in(path);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines;
}

TEST(PlantBenchmarkCliTest, ASubsetWritesEveryFileAndAVerdict) {
  const std::string out = ::testing::TempDir() + "pb_cli";
  const auto run = RunBinary("--first 2 --cycles 1 --hand-scales --no-plots --quiet --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("goal "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("2 plants in"), std::string::npos) << run.output;
  for (const char* file : {"/results.csv", "/table.md", "/summary.json", "/distribution.csv",
                           "/plants/000/plant.yaml", "/plants/001/scenario.yaml"}) {
    EXPECT_TRUE(std::filesystem::exists(out + file)) << file;
  }
  EXPECT_EQ(Lines(out + "/results.csv"), 3);  // the header and two plants
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  EXPECT_EQ(summary["plants"], 2);
  EXPECT_EQ(summary["cycles"], 1);
  EXPECT_EQ(summary["results"].size(), 2u);
}

TEST(PlantBenchmarkCliTest, RequireGoalExitsOneWhenTheGoalIsMissed) {
  const std::string out = ::testing::TempDir() + "pb_cli_goal";
  // No network reaches 1e-9 × DMC alone after one cycle.
  const auto run = RunBinary(
      "--plant 2 --cycles 1 --hand-scales --no-plots --quiet --goal-ratio 1e-9 "
      "--require-goal --out " +
      out);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("goal missed"), std::string::npos) << run.output;
}

TEST(PlantBenchmarkCliTest, ABadCommandLineExitsTwo) {
  EXPECT_EQ(RunBinary("--plants 0").exit_code, 2);
  EXPECT_EQ(RunBinary("--no-such-option").exit_code, 2);
  EXPECT_EQ(RunBinary("--plants 5 --plant 7").exit_code, 2);
  const auto bad_yaml =
      RunBinary("--learner-yaml '[1, 2]' --out " + ::testing::TempDir() + "pb_bad");
  EXPECT_EQ(bad_yaml.exit_code, 2) << bad_yaml.output;
  EXPECT_NE(bad_yaml.output.find("--learner-yaml"), std::string::npos) << bad_yaml.output;
}

}  // namespace
