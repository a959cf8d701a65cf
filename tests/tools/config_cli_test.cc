// Every process that reads a scenario, run as a user runs it, on one with a misspelled
// section: each stops with exit code 2 and the same message (the key and the suggestion),
// before it joins the DDS domain.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "tests/support/run_command.h"
#include "tests/support/test_domain.h"
#include "tests/support/test_folder.h"

namespace neurodmc::testing {
namespace {

const std::string kSource = NEURODMC_SOURCE_DIR;
const std::string kBin = std::string(NEURODMC_BINARY_DIR) + "/bin/";

// The Wood-Berry scenario with its learner section misspelled `lerner:`, its plant paths
// absolute.
std::string MisspelledScenario() {
  std::ifstream in(kSource + "/tools/scenarios/wood_berry.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  for (auto at = text.find("../../plant"); at != std::string::npos; at = text.find("../../plant")) {
    text.replace(at, 11, kSource + "/plant");
  }
  text.replace(text.find("\nlearner:"), 9, "\nlerner:");
  const std::string path = TestFolder("config-cli") + "/lerner.yaml";
  std::ofstream(path) << text;
  return path;
}

TEST(ConfigCliTest, EveryProcessRefusesAMisspelledSectionWithExitTwoAndTheSameMessage) {
  const std::string scenario = MisspelledScenario();
  const std::string expected = scenario + ": key 'lerner': unknown key (did you mean 'learner'?)";
  const std::string domain = " --domain " + std::to_string(TestDomain());
  const std::string out = TestFolder("config-cli-out");
  const std::vector<std::string> commands{
      "neurodmc-plant --config " + scenario + domain,
      "neurodmc-controller --config " + scenario + domain,
      "neurodmc-monitor --config " + scenario + domain + " --out " + out + "/monitor",
      "neurodmc-launch " + scenario + domain + " --out " + out + "/launch",
      "neurodmc-experiment wb-train --scenario " + scenario + " --out " + out + "/experiment",
      "neurodmc-steptest --config " + scenario + domain + " --out " + out + "/model.csv",
  };
  for (const std::string& command : commands) {
    const CommandResult run = RunCommand(kBin + command, /*merge_stderr=*/true);
    EXPECT_EQ(run.exit_code, 2) << command << "\n" << run.output;
    EXPECT_NE(run.output.find(expected), std::string::npos) << command << "\n" << run.output;
  }
}

// Weights that could not be saved used to be found lost at the end of a run (16 "cannot save
// weights" lines, exit 0): the checkpoint is now written once at start.
TEST(ConfigCliTest, ACheckpointThatCannotBeWrittenStopsTheControllerBeforeTheFirstSample) {
  const std::string checkpoint = TestFolder("config-cli-checkpoint") + "/no/such/folder/w.txt";
  const CommandResult run =
      RunCommand(kBin + "neurodmc-controller --config " + kSource +
                     "/tools/scenarios/wood_berry.yaml --domain " + std::to_string(TestDomain()) +
                     " --checkpoint " + checkpoint,
                 /*merge_stderr=*/true);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find(checkpoint + ": --checkpoint: SaveWeights: cannot write"),
            std::string::npos)
      << run.output;
  EXPECT_EQ(run.output.find("waiting for measurements"), std::string::npos) << run.output;
}

// A bad command line is bad input: exit 2, as documented, not CLI11's own codes (105 and up);
// --help is exit 0; the launcher's one scenario is required, given either way.
TEST(ConfigCliTest, EveryProcessGivesExitTwoForABadCommandLineAndZeroForHelp) {
  const std::vector<std::string> binaries{
      "neurodmc-plant",  "neurodmc-controller", "neurodmc-monitor",    "neurodmc-launch",
      "neurodmc-replay", "neurodmc-steptest",   "neurodmc-experiment", "neurodmc-config-keys"};
  for (const std::string& binary : binaries) {
    const CommandResult bad = RunCommand(kBin + binary + " --no-such-option", true);
    EXPECT_EQ(bad.exit_code, 2) << binary << "\n" << bad.output;
    // CLI11's message (the first problem it finds) and where to look.
    EXPECT_NE(bad.output.find("Run with --help"), std::string::npos) << binary << "\n"
                                                                     << bad.output;
    const CommandResult help = RunCommand(kBin + binary + " --help", true);
    EXPECT_EQ(help.exit_code, 0) << binary << "\n" << help.output;
  }
  const CommandResult launch_help = RunCommand(kBin + "neurodmc-launch --help", true);
  EXPECT_EQ(launch_help.output.find("REQUIRED"), std::string::npos) << launch_help.output;
  const CommandResult no_scenario = RunCommand(kBin + "neurodmc-launch", true);
  EXPECT_EQ(no_scenario.exit_code, 2) << no_scenario.output;
  EXPECT_NE(no_scenario.output.find("a scenario is required"), std::string::npos)
      << no_scenario.output;
}

}  // namespace
}  // namespace neurodmc::testing
