// The README's three-terminal recipe, run as written (its commands are read from README.md):
// the monitor, started first, records every cycle, and ends by itself when the plant's run
// ends. (It used to start recording at sample 111: the plant started once the controller
// had matched, before its writers knew the monitor's reader.)
#include <gtest/gtest.h>

#include <sstream>

#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

// The command lines of the code block after "In separate terminals" in README.md.
std::vector<std::vector<std::string>> RecipeCommands() {
  std::istringstream readme(ReadFile(std::string(NEURODMC_SOURCE_DIR) + "/README.md"));
  std::vector<std::vector<std::string>> commands;
  std::string line;
  while (std::getline(readme, line) && line.find("In separate terminals") == std::string::npos) {
  }
  while (std::getline(readme, line) && line.rfind("```", 0) != 0) {
  }
  while (std::getline(readme, line) && line.rfind("```", 0) != 0) {
    std::istringstream words(line);
    std::vector<std::string> argv;
    for (std::string word; words >> word;) argv.push_back(word);
    if (!argv.empty()) commands.push_back(argv);
  }
  return commands;
}

// The recipe's arguments where this build and this test differ: the binaries and the source
// files by their paths, and a domain of the test's own.
std::vector<std::string> ForThisTest(std::vector<std::string> argv, int domain) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    std::string& word = argv[i];
    if (word.rfind("build/bin/", 0) == 0) {
      word = Binary(word.substr(std::string("build/bin/").size()));
    } else if (word.rfind("tools/", 0) == 0) {
      word = std::string(NEURODMC_SOURCE_DIR) + "/" + word;
    } else if (i > 0 && argv[i - 1] == "--domain") {
      word = std::to_string(domain);
    }
  }
  return argv;
}

TEST(ReadmeRecipeTest, TheThreeTerminalRecipeRecordsEveryCycleAndEndsWithThePlant) {
  const std::vector<std::vector<std::string>> recipe = RecipeCommands();
  ASSERT_EQ(recipe.size(), 3u) << "README.md: the three-terminal block moved or changed";
  ASSERT_NE(recipe[0][0].find("neurodmc-monitor"), std::string::npos);
  ASSERT_NE(recipe[1][0].find("neurodmc-controller"), std::string::npos);
  ASSERT_NE(recipe[2][0].find("neurodmc-plant"), std::string::npos);
  const std::string folder = TestFolder("readme_recipe");  // the terminals' working folder
  const int domain = TestDomain();
  auto start = [&](const std::vector<std::string>& command, const std::string& name) {
    process::ChildOptions options;
    options.log_path = folder + "/" + name + ".log";
    options.working_dir = folder;
    options.end_with_parent = true;
    return process::ChildProcess(ForThisTest(command, domain), options);
  };
  // One after the other, as a user starts them in three terminals.
  process::ChildProcess monitor = start(recipe[0], "monitor");
  process::ChildProcess controller = start(recipe[1], "controller");
  process::ChildProcess plant = start(recipe[2], "plant");

  const auto plant_code = plant.Wait(180s);
  ASSERT_TRUE(plant_code.has_value()) << ReadFile(folder + "/plant.log");
  EXPECT_EQ(*plant_code, 0) << ReadFile(folder + "/plant.log");
  // The plant's end of its run ends the monitor, which exports.
  const auto monitor_code = monitor.Wait(60s);
  ASSERT_TRUE(monitor_code.has_value()) << "the monitor did not end with the plant\n"
                                        << ReadFile(folder + "/monitor.log");
  EXPECT_EQ(*monitor_code, 0) << ReadFile(folder + "/monitor.log");
  EXPECT_TRUE(FileContains(folder + "/monitor.log", "the plant ended its run"));
  EXPECT_EQ(controller.Stop(), 0) << ReadFile(folder + "/controller.log");
  EXPECT_TRUE(FileContains(folder + "/controller.log", "the plant ended its run"));

  const nlohmann::json plant_summary = ReadJson(folder + "/out/monitor/loop1/summary.json");
  ASSERT_TRUE(plant_summary.is_object()) << ReadFile(folder + "/monitor.log");
  const nlohmann::json& cycles = plant_summary["cycles"];
  ASSERT_FALSE(cycles.empty()) << plant_summary;
  EXPECT_EQ(cycles.front().get<int>(), 1) << "cycle 1 is missing: " << plant_summary;
  const long samples = plant_summary["samples"].get<long>();
  EXPECT_EQ(static_cast<long>(cycles.size()) * plant_summary["cycle_samples"].get<long>(), samples)
      << "every sample of the run is in a complete cycle: " << plant_summary;
  std::cout << "the monitor recorded " << samples << " samples in " << cycles.size()
            << " complete cycles\n";
}

}  // namespace
}  // namespace neurodmc::testing
