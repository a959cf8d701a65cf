#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tools/config/config_node.h"
#include "tools/config/scenario.h"

namespace neurodmc::config {
namespace {

const std::string kScenarios = std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/";
const std::string kModels = std::string(NEURODMC_SOURCE_DIR) + "/plant/models/";

TEST(ConfigTest, ShippedScenariosLoad) {
  const Scenario wb = LoadScenario(kScenarios + "wood_berry.yaml");
  EXPECT_EQ(wb.plant.num_outputs(), 2);
  EXPECT_EQ(wb.dmc.prediction_horizon, 40);
  EXPECT_EQ(wb.SamplesIn(wb.training.cycle_duration), 300);
  ASSERT_TRUE(wb.mismatch_plant.has_value());
  EXPECT_EQ(wb.mismatch_plant->transfer_functions->at(0, 0).gain, 9.0);
  const Scenario wo = LoadScenario(kScenarios + "williams_otto.yaml");
  EXPECT_EQ(wo.plant.type, "williams_otto");
  EXPECT_EQ(wo.model.source, ModelSpec::Source::kStepTest);
}

TEST(ConfigTest, EveryPlantFileLoads) {
  for (const char* name : {"wood_berry_paper.yaml", "wood_berry_1973.yaml",
                           "wood_berry_mismatch.yaml", "williams_otto.yaml"}) {
    const PlantFile file = LoadPlantFile(kModels + name);
    EXPECT_NE(MakePlant(file), nullptr) << name;
  }
  const PlantFile original = LoadPlantFile(kModels + "wood_berry_1973.yaml");
  EXPECT_EQ(original.transfer_functions->at(1, 1).gain, -19.4);
  EXPECT_EQ(original.transfer_functions->at(0, 2).dead_time, 8.1);
}

// A plant that is not 2 × 2 with one disturbance is a new file, not new code.
TEST(ConfigTest, AnySizeOfTransferFunctionMatrixIsAFile) {
  const std::string path = ::testing::TempDir() + "three_by_two.yaml";
  std::ofstream(path) << R"(name: three-by-two
type: transfer_function_matrix
sample_time: 1.0
outputs: [{name: a}, {name: b}, {name: c}]
inputs: [{name: u1}, {name: u2}]
disturbances: [{name: d1}, {name: d2}]
transfer_functions:
  - [[1, 2, 0.5], [0.5, 3, 0], [0.2, 4, 1.5], [0, 1, 0]]
  - [[0.3, 1, 0], [1.2, 5, 2.5], [0, 1, 0], [0.7, 2, 0.3]]
  - [[-0.4, 2, 1], [0.9, 1, 0.2], [0.1, 1, 0], [0.4, 3, 2]]
)";
  const PlantFile file = LoadPlantFile(path);
  EXPECT_EQ(file.num_outputs(), 3);
  EXPECT_EQ(file.num_disturbances(), 2);
  const auto plant = MakePlant(file);
  EXPECT_EQ(plant->Advance(Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)),
            plant::AdvanceStatus::kOk);
}

// @p text with every @p from replaced by @p to.
std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// The shipped Wood-Berry scenario, its relative plant paths made absolute.
std::string WoodBerryScenarioText() {
  std::ifstream in(kScenarios + "wood_berry.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  return ReplaceAll(text, "../../plant", std::string(NEURODMC_SOURCE_DIR) + "/plant");
}

// Writes the Wood-Berry scenario with one line replaced, and expects a ConfigError that
// names the file and the key.
void ExpectConfigError(const std::string& from, const std::string& to, const std::string& key,
                       const std::string& reason) {
  const std::string text = WoodBerryScenarioText();
  const std::string changed = ReplaceAll(text, from, to);
  ASSERT_NE(changed, text) << "'" << from << "' not found";
  const std::string path = ::testing::TempDir() + "bad_scenario.yaml";
  std::ofstream(path) << changed;
  try {
    LoadScenario(path);
    ADD_FAILURE() << "no error for " << to;
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("bad_scenario.yaml"), std::string::npos) << message;
    EXPECT_NE(message.find("'" + key + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(reason), std::string::npos) << message;
  }
}

TEST(ConfigTest, BadValuesNameFileKeyAndReason) {
  ExpectConfigError("  prediction_horizon: 40", "  prediction_horizon: -4",
                    "dmc.prediction_horizon", "positive integer");
  ExpectConfigError("  control_horizon: 5       # N", "", "dmc.control_horizon", "missing");
  ExpectConfigError("output_weights: [1, 1]", "output_weights: [1, 1, 1]", "dmc.output_weights",
                    "expected 2 entries");
  const std::string delays = "  delays: [0, 1, 2, 3]";
  ExpectConfigError(delays, delays + "\n  learning_rate: .nan", "learner.learning_rate", "finite");
  ExpectConfigError(delays, delays + "\n  disturbance_scale: [0]", "learner.disturbance_scale",
                    "> 0");
  ExpectConfigError(delays, delays + "\n  update: fast", "learner.update", "unknown update");
  ExpectConfigError(delays, delays + "\n  disturbance_range: [-1]", "learner.disturbance_range",
                    "> 0");
  ExpectConfigError("  horizon: 200", "  horizon: 20", "model", "shorter than the prediction");
  ExpectConfigError("seed: 11", "seed: eleven", "experiments.training.seed", "seed");
  ExpectConfigError("source: transfer_functions", "source: magic", "model.source", "unknown");
}

// Writes the Wood-Berry scenario with @p extra appended, and loads it.
Scenario WoodBerryWith(const std::string& extra) {
  const std::string path = ::testing::TempDir() + "operating_point_scenario.yaml";
  std::ofstream(path) << WoodBerryScenarioText() << "\n" << extra;
  return LoadScenario(path);
}

TEST(ConfigTest, TheOperatingPointIsThePlantsSteadyStateUnlessTheScenarioSaysOtherwise) {
  const Scenario wb = LoadScenario(kScenarios + "wood_berry.yaml");
  EXPECT_EQ(wb.operating_point.outputs, Eigen::Vector2d(96.25, 0.5));
  EXPECT_EQ(wb.operating_point.inputs, Eigen::Vector2d(1.95, 1.71));
  EXPECT_EQ(wb.operating_point.disturbances, Eigen::VectorXd::Constant(1, 2.45));
  EXPECT_FALSE(wb.operating_point.capture_outputs);
  // Williams-Otto's CVs: the steady state the reactor settles at (Table 1, x_c and x_g).
  const Scenario wo = LoadScenario(kScenarios + "williams_otto.yaml");
  EXPECT_NEAR(wo.operating_point.outputs[0], 0.0353, 1e-4);
  EXPECT_NEAR(wo.operating_point.outputs[1], 0.0163, 1e-4);

  const Scenario given = WoodBerryWith(
      "operating_point:\n  outputs: capture\n  inputs: [2.0, 1.5]\n  disturbances: [2.5]\n");
  EXPECT_TRUE(given.operating_point.capture_outputs);
  EXPECT_FALSE(given.operating_point.capture_disturbances);
  EXPECT_EQ(given.operating_point.inputs, Eigen::Vector2d(2.0, 1.5));
  EXPECT_EQ(given.operating_point.disturbances, Eigen::VectorXd::Constant(1, 2.5));
  // The MVs come from the first applied-MV readback.
  EXPECT_TRUE(
      WoodBerryWith("operating_point:\n  inputs: capture\n").operating_point.capture_inputs);
  EXPECT_FALSE(given.operating_point.capture_inputs);
  EXPECT_THROW(WoodBerryWith("operating_point:\n  inputs: [1]\n"), ConfigError);
  EXPECT_THROW(WoodBerryWith("operating_point:\n  outputs: [1, 2, 3]\n"), ConfigError);
  EXPECT_THROW(WoodBerryWith("operating_point: 3\n"), ConfigError);
}

TEST(ConfigTest, BadPlantFilesNameTheKey) {
  const std::string path = ::testing::TempDir() + "bad_plant.yaml";
  std::ofstream(path) << R"(name: bad
type: transfer_function_matrix
sample_time: 3.0
outputs: [{name: y}]
inputs: [{name: u}]
transfer_functions:
  - [[1.0, -2.0, 0.0]]
)";
  try {
    LoadPlantFile(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("transfer_functions[0][0]"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("time constant"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadPlantFile("/nonexistent/plant.yaml"), ConfigError);
  std::ofstream(path) << "name: [unclosed\n";
  EXPECT_THROW(LoadPlantFile(path), ConfigError);
  // Found by tests/fuzz: a folder for a file (`plant: ../../plant/models/`) let the stream's
  // own exception out, and the process ended on it.
  try {
    LoadPlantFile(::testing::TempDir());
    FAIL() << "a folder was read as a plant file";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder, not a file"), std::string::npos) << e.what();
  }
}

// learner.supervisor: on by default with the window of one training cycle; its keys are read
// and checked, naming the key.
TEST(ConfigTest, TheSupervisorComesFromTheLearnerSection) {
  const Scenario wb = LoadScenario(kScenarios + "wood_berry.yaml");
  EXPECT_TRUE(wb.learner.supervisor.enabled);
  EXPECT_EQ(wb.learner.supervisor.window, 300);  // 900 min / 3 min
  EXPECT_EQ(wb.learner.supervisor.tracking_factor, learner::SupervisorSettings().tracking_factor);
  EXPECT_EQ(LoadScenario(kScenarios + "williams_otto.yaml").learner.supervisor.window, 500);
  const auto model = BuildModel(wb);
  const controller::NeuralDmc built = BuildController(wb, model, ControllerKind::kNeuralDmc);
  ASSERT_NE(built.supervisor(), nullptr);
  EXPECT_EQ(built.supervisor()->settings().window, 300);

  const std::string line = "  delays: [0, 1, 2, 3]";
  const std::string path = ::testing::TempDir() + "supervisor_scenario.yaml";
  std::ofstream(path) << ReplaceAll(WoodBerryScenarioText(), line,
                                    line +
                                        "\n  supervisor:\n    enabled: false\n    window: 120\n"
                                        "    tracking_factor: 3\n    tracking_reference: 0.2\n"
                                        "    weight_rms_limit: 5\n    cv_scale: [1, 2]\n   ");
  const Scenario given = LoadScenario(path);
  const learner::SupervisorSettings& s = given.learner.supervisor;
  EXPECT_FALSE(s.enabled);
  EXPECT_EQ(s.window, 120);
  EXPECT_EQ(s.tracking_factor, 3.0);
  EXPECT_EQ(s.tracking_reference, 0.2);
  EXPECT_EQ(s.weight_rms_limit, 5.0);
  EXPECT_EQ(s.cv_scale, Eigen::Vector2d(1, 2));
  EXPECT_EQ(s.training_rise_factor, 4.0) << "an absent key keeps its default";
  EXPECT_EQ(BuildController(given, model, ControllerKind::kNeuralDmc).supervisor(), nullptr);

  ExpectConfigError(line, line + "\n  supervisor:\n    tracking_factor: 1\n   ",
                    "learner.supervisor.tracking_factor", "> 1");
  ExpectConfigError(line, line + "\n  supervisor:\n    window: 1\n   ", "learner.supervisor.window",
                    "at least 2");
  ExpectConfigError(line, line + "\n  supervisor:\n    cv_scale: [1]\n   ",
                    "learner.supervisor.cv_scale", "expected 2 entries");
  ExpectConfigError(line, line + "\n  supervisor:\n    windw: 100\n   ", "learner.supervisor.windw",
                    "window");
}

}  // namespace
}  // namespace neurodmc::config
