// The schemas of the scenario and plant files: every shipped file passes them, the
// misspellings a new user made are refused by every loader with the key and the
// suggestion, and tools/config/KEYS.md is what they generate.
#include "tools/config/file_schemas.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/config_error.h"
#include "tests/support/test_folder.h"
#include "tools/config/plant_file.h"
#include "tools/config/plant_scenario.h"
#include "tools/config/scenario.h"

namespace neurodmc::config {
namespace {

const std::string kSource = NEURODMC_SOURCE_DIR;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

TEST(FileSchemasTest, EveryShippedFilePasses) {
  int files = 0;
  for (const char* folder : {"/plant/models", "/tools/scenarios", "/tools/examples/mixing_tank"}) {
    for (const auto& entry : std::filesystem::directory_iterator(kSource + folder)) {
      if (entry.path().extension() != ".yaml") continue;
      const std::string path = entry.path().string();
      const YAML::Node root = YAML::LoadFile(path);
      // A plant file names its type; a scenario names its plant.
      const KeySpec& schema = root["type"] ? PlantFileSchema() : ScenarioSchema();
      EXPECT_NO_THROW(CheckKnownKeys(root, schema, path)) << path;
      ++files;
    }
  }
  EXPECT_GE(files, 8);
}

// The Wood-Berry scenario with @p from replaced by @p to, its relative plant paths made
// absolute, written to @p name in a folder of this test.
std::string WoodBerryWith(const std::string& from, const std::string& to,
                          const std::string& name = "misspelled.yaml") {
  std::string text = ReadText(kSource + "/tools/scenarios/wood_berry.yaml");
  for (auto at = text.find("../../plant"); at != std::string::npos; at = text.find("../../plant")) {
    text.replace(at, 11, kSource + "/plant");
  }
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string path = neurodmc::testing::TestFolder("schemas") + "/" + name;
  std::ofstream(path) << text;
  return path;
}

template <class Load>
std::string ErrorOf(Load&& load) {
  try {
    load();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Each misspelling of issue 9, refused the same way by the plant's loader (the plant, the
// monitor, the launcher) and the controller's (the controller, neurodmc-experiment).
TEST(FileSchemasTest, TheMisspellingsUsersMadeAreRefusedByEveryLoaderWithASuggestion) {
  struct Case {
    const char* from;
    const char* to;
    const char* message;
  };
  const Case cases[] = {
      {"  move_suppression: [1, 1]", "  move_supression: [100, 100]",
       "key 'dmc.move_supression': unknown key (did you mean 'move_suppression'?)"},
      {"  delays: [0, 1, 2, 3]", "  delays: [0, 1, 2, 3]\n  learnig_rate: 0.01",
       "key 'learner.learnig_rate': unknown key (did you mean 'learning_rate'?)"},
      {"\nlearner:", "\noperating_piont: {inputs: [1.95, 1.71]}\nlearner:",
       "key 'operating_piont': unknown key (did you mean 'operating_point'?)"},
      {"\nlearner:", "\nlerner:", "key 'lerner': unknown key (did you mean 'learner'?)"},
      {"\nexperiments:", "\nexperimnets:",
       "key 'experimnets': unknown key (did you mean 'experiments'?)"},
  };
  for (const Case& c : cases) {
    const std::string path = WoodBerryWith(c.from, c.to);
    const std::string plant_side = ErrorOf([&] { LoadPlantScenario(path); });
    const std::string controller_side = ErrorOf([&] { LoadScenario(path); });
    EXPECT_EQ(plant_side, path + ": " + c.message) << c.to;
    EXPECT_EQ(controller_side, plant_side) << c.to;
  }
}

TEST(FileSchemasTest, APlantFileWithAnUnknownKeyIsRefused) {
  const std::string path = ::testing::TempDir() + "typo_plant.yaml";
  std::ofstream(path) << "name: p\ntype: transfer_function_matrix\nsample_time: 1\n"
                         "outputs: [{name: y, unit: m}]\ninputs: [{name: u, steady_stat: 1}]\n"
                         "transfer_functions: [[[1, 1, 0]]]\n";
  EXPECT_EQ(ErrorOf([&] { LoadPlantFile(path); }),
            path + ": key 'inputs[0].steady_stat': unknown key (did you mean 'steady_state'?)");
}

// A scenario without experiments.fault is fine for everything but wb-fault.
TEST(FileSchemasTest, NoSectionIsDemandedByALoaderThatDoesNotUseIt) {
  const std::string path = WoodBerryWith(
      "  fault:                        # Fig. 8c: half of the weights set to zero\n"
      "    fraction: 0.5\n    seeds: [1, 2, 3, 4, 5, 6, 7, 8]\n",
      "");
  EXPECT_EQ(ReadText(path).find("fault:"), std::string::npos);
  EXPECT_EQ(ErrorOf([&] { LoadScenario(path); }), "");
}

TEST(FileSchemasTest, TheCommittedKeyReferenceIsTheSchemas) {
  EXPECT_EQ(ReadText(kSource + "/tools/config/KEYS.md"), ConfigKeyReference())
      << "regenerate it: build/bin/neurodmc-config-keys --out tools/config/KEYS.md";
}

}  // namespace
}  // namespace neurodmc::config
