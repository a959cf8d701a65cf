// neurodmc-steptest against the real plant process over DDS: the identified model against
// the exact one (Wood-Berry: the analytic transfer functions; Williams-Otto: the
// perturbation model of the scenario), with and without measurement noise, and a
// controller built from the identified model against one built from the exact model.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "controller/step_response_model.h"
#include "tests/integration/process_test_support.h"
#include "tests/support/run_command.h"
#include "tests/support/test_domain.h"
#include "tools/config/scenario.h"
#include "tools/modeling/plant_step_response.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

std::string WilliamsOttoScenario() {
  return std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/williams_otto.yaml";
}

std::string Join(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& a : argv) line += (line.empty() ? "" : " ") + a;
  return line;
}

struct StepTestRun {
  int plant_exit = -1;
  int steptest_exit = -1;
  std::string model_csv;
  std::string logs;
  nlohmann::json report;
};

// Runs neurodmc-steptest against a lockstep (or, with --time-scale in plant_extra, a
// real-time) neurodmc-plant for exactly the plan's samples, which --dry-run tells.
StepTestRun RunStepTest(const std::string& name, const std::string& scenario,
                        const std::vector<std::string>& plant_extra,
                        const std::vector<std::string>& steptest_extra, bool lockstep = true) {
  const std::string folder = TestFolder(name);
  const std::string domain = std::to_string(TestDomain());
  const std::string loop = TestLoopId(name);
  StepTestRun run;
  run.model_csv = folder + "/model.csv";
  std::vector<std::string> steptest{Binary("neurodmc-steptest"),
                                    "--config",
                                    scenario,
                                    "--domain",
                                    domain,
                                    "--loop-id",
                                    loop,
                                    "--out",
                                    run.model_csv,
                                    "--no-plot"};
  steptest.insert(steptest.end(), steptest_extra.begin(), steptest_extra.end());
  const CommandResult dry = RunCommand(Join(steptest) + " --dry-run", false);
  EXPECT_EQ(dry.exit_code, 0) << dry.output;
  const nlohmann::json plan = nlohmann::json::parse(dry.output, nullptr, false);
  if (plan.is_discarded() || !plan.contains("samples")) {
    ADD_FAILURE() << "--dry-run printed: " << dry.output;
    return run;
  }
  std::vector<std::string> plant{Binary("neurodmc-plant"),
                                 "--config",
                                 scenario,
                                 "--domain",
                                 domain,
                                 "--loop-id",
                                 loop,
                                 "--samples",
                                 std::to_string(plan["samples"].get<int>())};
  if (lockstep) plant.push_back("--lockstep");
  plant.insert(plant.end(), plant_extra.begin(), plant_extra.end());

  process::ChildProcess steptest_process(steptest, folder + "/steptest.log");
  process::ChildProcess plant_process(plant, folder + "/plant.log");
  const auto steptest_code = steptest_process.Wait(180s);
  run.steptest_exit = steptest_code ? *steptest_code : steptest_process.Stop();
  const auto plant_code = plant_process.Wait(30s);
  run.plant_exit = plant_code ? *plant_code : plant_process.Stop();
  run.logs = ReadFile(folder + "/steptest.log") + ReadFile(folder + "/plant.log");
  run.report = ReadJson(folder + "/model.json");
  return run;
}

// The largest |identified − exact| of each element, next to the element's largest |S|.
struct ElementError {
  double error = 0.0;
  double scale = 0.0;
  double stated = 0.0;  // the report's largest standard error
};

std::vector<ElementError> InputColumnErrors(const controller::StepResponseModel& identified,
                                            const controller::StepResponseModel& exact,
                                            const nlohmann::json& report) {
  std::vector<ElementError> errors;
  const int ny = exact.num_outputs();
  const int nu = exact.num_inputs();
  const int nd = exact.num_disturbances();
  for (int o = 0; o < ny; ++o) {
    for (int j = 0; j < nu; ++j) {
      ElementError e;
      for (int i = 1; i <= exact.horizon; ++i) {
        e.error =
            std::max(e.error, std::abs(identified.input_step(i)(o, j) - exact.input_step(i)(o, j)));
        e.scale = std::max(e.scale, std::abs(exact.input_step(i)(o, j)));
      }
      e.stated = report["elements"][o * (nu + nd) + j]["max_standard_error"].get<double>();
      std::printf(
          "y%d/u%d: largest error %.3g of largest |S| %.3g (%.3g %%), stated standard "
          "error %.3g\n",
          o + 1, j + 1, e.error, e.scale, 100.0 * e.error / e.scale, e.stated);
      errors.push_back(e);
    }
  }
  return errors;
}

double MaxAbs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

controller::StepResponseModel ExactModel(const std::string& scenario) {
  return config::BuildModel(config::LoadScenario(scenario));
}

// Wood-Berry, noise-free: the wire carries doubles exactly and the plant is linear, so the
// identified coefficients equal the analytic ones up to the least squares' rounding.
// Stated tolerance: 1e-6 (mol% per lb/min; the largest coefficient is 19.8).
TEST(StepTestIntegrationTest, WoodBerryMatchesTheAnalyticModel) {
  const StepTestRun run =
      RunStepTest("wb_exact", WoodBerryScenario(), {"--pattern", "hold"}, {"--step", "0.1", "0.1"});
  ASSERT_EQ(run.steptest_exit, 0) << run.logs;
  EXPECT_EQ(run.plant_exit, 0) << run.logs;
  const controller::StepResponseModel identified = controller::ReadStepResponseCsv(run.model_csv);
  const controller::StepResponseModel exact = ExactModel(WoodBerryScenario());
  ASSERT_EQ(identified.horizon, exact.horizon);
  EXPECT_EQ(identified.sample_time, exact.sample_time);
  for (const ElementError& e : InputColumnErrors(identified, exact, run.report)) {
    EXPECT_LT(e.error, 1e-6);
  }
  EXPECT_TRUE(identified.disturbance_steps.isZero(0.0));  // the feed was held
  EXPECT_FALSE(run.report["disturbances"][0]["moved"].get<bool>());
  EXPECT_LT(run.report["fit"]["residual_rms"][0].get<double>(), 1e-9);
  // The absolute values came over the wire: the fit's rest level is the steady state.
  EXPECT_NEAR(run.report["fit"]["rest_output"][0].get<double>(), 96.25, 1e-9);
  EXPECT_EQ(run.report["samples"].get<int>(), 1000);
}

// With noise of 0.02 mol% on both CVs and 3 repeats of 0.1 lb/min: each coefficient's
// standard error is about 0.11 (mol% per lb/min). Stated tolerance: every coefficient within
// 5 of the report's own standard errors (the largest of 200 is about 3), and those at most
// 0.15; so every element within 4 % of its largest coefficient.
TEST(StepTestIntegrationTest, WoodBerryWithMeasurementNoiseStaysWithinTheLooserTolerance) {
  const StepTestRun run =
      RunStepTest("wb_noise", WoodBerryScenario(),
                  {"--pattern", "hold", "--measurement-noise", "0.02", "--noise-seed", "5"},
                  {"--step", "0.1", "0.1", "--repeats", "3"});
  ASSERT_EQ(run.steptest_exit, 0) << run.logs;
  const controller::StepResponseModel identified = controller::ReadStepResponseCsv(run.model_csv);
  const controller::StepResponseModel exact = ExactModel(WoodBerryScenario());
  for (const ElementError& e : InputColumnErrors(identified, exact, run.report)) {
    EXPECT_LT(e.error, 5.0 * e.stated);
    EXPECT_LT(e.stated, 0.15);
    EXPECT_LT(e.error, 0.75);
    EXPECT_GT(e.error, 0.01);  // the noise is really there
  }
  // The fit sees the noise the plant added.
  EXPECT_NEAR(run.report["fit"]["noise_sigma"][0].get<double>(), 0.02, 0.004);
  EXPECT_NEAR(run.report["fit"]["noise_sigma"][1].get<double>(), 0.02, 0.004);
}

// The plant cannot be told to step its feed, but the training pattern moves it while the
// MVs are stepped: observed, it is identified with them (exactly, without noise).
TEST(StepTestIntegrationTest, WoodBerryDisturbanceColumnsFromTheObservedFeed) {
  const StepTestRun run = RunStepTest("wb_feed", WoodBerryScenario(), {"--pattern", "training"},
                                      {"--step", "0.1", "0.1", "--identify-disturbance"});
  ASSERT_EQ(run.steptest_exit, 0) << run.logs;
  const controller::StepResponseModel identified = controller::ReadStepResponseCsv(run.model_csv);
  const controller::StepResponseModel exact = ExactModel(WoodBerryScenario());
  EXPECT_LT(MaxAbs(identified.input_steps - exact.input_steps), 1e-6);
  EXPECT_LT(MaxAbs(identified.disturbance_steps - exact.disturbance_steps), 1e-6);
  EXPECT_TRUE(run.report["disturbances"][0]["identified"].get<bool>());
}

TEST(StepTestIntegrationTest, IdentifyingAHeldDisturbanceFailsButKeepsTheRecord) {
  const StepTestRun run = RunStepTest("wb_held", WoodBerryScenario(), {"--pattern", "hold"},
                                      {"--step", "0.1", "0.1", "--identify-disturbance"});
  EXPECT_EQ(run.steptest_exit, 1) << run.logs;
  EXPECT_NE(run.logs.find("d1 never moved"), std::string::npos) << run.logs;
  EXPECT_FALSE(std::filesystem::exists(run.model_csv));
  const std::string record =
      ReadFile(run.model_csv.substr(0, run.model_csv.size() - 4) + "_record.csv");
  EXPECT_EQ(record.rfind("k,u:reflux,u:steam,d:feed,y:x_D,y:x_B\n", 0), 0u)
      << record.substr(0, 200);
}

// Williams-Otto is nonlinear: the scenario's model perturbs the simulator with +1 steps
// from the steady state; the step test steps +1 and back, so the fit is the average of
// the up and the down responses (a step of 1 kg/s is 30 % of F_a). Stated tolerance: every
// element within 10 % of its largest coefficient (measured: 2-6 %).
TEST(StepTestIntegrationTest, WilliamsOttoMatchesThePerturbationModel) {
  const StepTestRun run = RunStepTest("wo", WilliamsOttoScenario(), {"--pattern", "hold"}, {});
  ASSERT_EQ(run.steptest_exit, 0) << run.logs;
  EXPECT_EQ(run.plant_exit, 0) << run.logs;
  const controller::StepResponseModel identified = controller::ReadStepResponseCsv(run.model_csv);
  const controller::StepResponseModel exact = ExactModel(WilliamsOttoScenario());
  ASSERT_EQ(identified.horizon, exact.horizon);
  for (const ElementError& e : InputColumnErrors(identified, exact, run.report)) {
    EXPECT_LT(e.error, 0.10 * e.scale);
  }
}

// A copy of the Wood-Berry scenario whose DMC model is the identified CSV (paths absolute,
// made here from the source folder).
std::string ScenarioWithCsvModel(const std::string& csv, const std::string& path) {
  const std::filesystem::path models = std::filesystem::path(NEURODMC_SOURCE_DIR) / "plant/models";
  YAML::Node root = YAML::LoadFile(WoodBerryScenario());
  root["plant"] = (models / "wood_berry_paper.yaml").string();
  root["experiments"]["mismatch"]["plant"] = (models / "wood_berry_mismatch.yaml").string();
  YAML::Node model;
  model["source"] = "csv";
  model["file"] = csv;
  root["model"] = model;
  // The step test moves the MVs only, so the identified model has no disturbance response
  // to make the learner's scales from (learner/LEARNING.md): give those the exact model makes.
  root["learner"]["output_scale"] = std::vector<double>{0.135, 0.292};
  root["learner"]["disturbance_scale"] = std::vector<double>{0.5};
  std::ofstream(path) << YAML::Dump(root) << "\n";
  return path;
}

nlohmann::json Train(const std::string& scenario, const std::string& folder) {
  const CommandResult result =
      RunCommand(Join({Binary("neurodmc-experiment"), "wb-train", "--scenario", scenario,
                       "--cycles", "10", "--out", folder, "--no-plots", "--quiet"}),
                 true);
  EXPECT_EQ(result.exit_code, 0) << result.output;
  return ReadJson(folder + "/summary.json")["experiments"]["wb_train"];
}

double Total(const nlohmann::json& ise) {
  double sum = 0.0;
  for (const auto& v : ise) sum += v.get<double>();
  return sum;
}

// A model identified through measurement noise of 0.005 mol% (2 repeats). The paper's tuning
// is sensitive to the first coefficients: at 0.01 mol% (errors about 0.05 per coefficient)
// the learning loop diverged within 10 cycles, so this noise level is about the limit for
// 0.1 lb/min steps. Stated tolerance: after 10 training cycles the final-cycle ISE with the
// identified model is within 2 % of DMC alone's ISE of the exact model's (learning removes
// about 97 % of it, so the model's errors weigh on the few % left: 3.35 against 2.64
// measured, a gap of 0.8 % of DMC alone's 88.9), DMC alone within 10 %, and both learners end
// below a quarter of DMC alone.
TEST(StepTestIntegrationTest, ControllerFromTheIdentifiedModelLearnsAsWellAsFromTheExactOne) {
  const StepTestRun run =
      RunStepTest("wb_learn", WoodBerryScenario(),
                  {"--pattern", "hold", "--measurement-noise", "0.005", "--noise-seed", "9"},
                  {"--step", "0.1", "0.1", "--repeats", "2"});
  ASSERT_EQ(run.steptest_exit, 0) << run.logs;
  const std::string folder = std::filesystem::path(run.model_csv).parent_path().string();
  const std::string scenario = ScenarioWithCsvModel(run.model_csv, folder + "/identified.yaml");
  const nlohmann::json identified = Train(scenario, folder + "/identified");
  const nlohmann::json exact = Train(WoodBerryScenario(), folder + "/exact");
  ASSERT_EQ(identified["ise_per_cycle"].size(), 10u) << identified;
  ASSERT_EQ(exact["ise_per_cycle"].size(), 10u) << exact;

  const double identified_final = Total(identified["ise_per_cycle"].back());
  const double exact_final = Total(exact["ise_per_cycle"].back());
  const double identified_dmc = Total(identified["dmc_alone_ise"]);
  const double exact_dmc = Total(exact["dmc_alone_ise"]);
  std::printf(
      "final-cycle ISE: identified %.4g, exact %.4g; DMC alone: identified %.4g, exact "
      "%.4g\n",
      identified_final, exact_final, identified_dmc, exact_dmc);
  EXPECT_NEAR(identified_final, exact_final, 0.02 * exact_dmc);
  EXPECT_NEAR(identified_dmc / exact_dmc, 1.0, 0.10);
  EXPECT_LT(identified_final, 0.25 * identified_dmc);
  EXPECT_LT(exact_final, 0.25 * exact_dmc);
}

// A real-time plant (3-min samples at ×12000: 15 ms each). A control that comes after the
// plant has advanced is held over by it; the step test tells that from the timestamps and
// records what was applied, so the model is as exact as in lockstep either way (the
// number of late controls is a benchmark, printed, not asserted). Shorter horizon to keep
// it to ~8 s: compared with the analytic responses at 100 samples (truncation residual
// 2e-5). Stated tolerance: 1e-4.
TEST(StepTestIntegrationTest, RealTimePlantGivesTheSameModel) {
  const StepTestRun run =
      RunStepTest("wb_rt", WoodBerryScenario(), {"--pattern", "hold", "--time-scale", "12000"},
                  {"--step", "0.1", "0.1", "--horizon", "100"}, /*lockstep=*/false);
  ASSERT_EQ(run.steptest_exit, 0) << run.logs;
  EXPECT_EQ(run.plant_exit, 0) << run.logs;
  const auto done = run.logs.find("done: ");
  std::printf("plant: %s; step test: %ld late controls found\n",
              done == std::string::npos ? "?" : run.logs.substr(done, 40).c_str(),
              run.report["late_controls"].get<long>());
  const config::Scenario scenario = config::LoadScenario(WoodBerryScenario());
  const controller::StepResponseModel exact = modeling::SampleStepResponse(
      *scenario.plant.transfer_functions, scenario.plant.sample_time, 100);
  const controller::StepResponseModel identified = controller::ReadStepResponseCsv(run.model_csv);
  for (const ElementError& e : InputColumnErrors(identified, exact, run.report)) {
    EXPECT_LT(e.error, 1e-4);
  }
}

TEST(StepTestIntegrationTest, NoPlantTimesOutAndBadSettingsAreConfigErrors) {
  const std::string folder = TestFolder("steptest_errors");
  const std::string common = Join({Binary("neurodmc-steptest"), "--config", WoodBerryScenario(),
                                   "--domain", std::to_string(TestDomain()), "--loop-id",
                                   TestLoopId("none"), "--out", folder + "/model.csv"});
  const CommandResult alone = RunCommand(common + " --step 0.1 0.1 --timeout 1", true);
  EXPECT_EQ(alone.exit_code, 3) << alone.output;
  EXPECT_NE(alone.output.find("no measurement for 1 s"), std::string::npos) << alone.output;
  EXPECT_FALSE(std::filesystem::exists(folder + "/model.csv"));

  const CommandResult wrong_size = RunCommand(common + " --step 0.1", true);
  EXPECT_EQ(wrong_size.exit_code, 2) << wrong_size.output;
  EXPECT_NE(wrong_size.output.find("one step per MV (2), got 1"), std::string::npos)
      << wrong_size.output;
  const CommandResult no_step = RunCommand(common, true);  // Wood-Berry's model has no steps
  EXPECT_EQ(no_step.exit_code, 2) << no_step.output;
  const CommandResult too_short = RunCommand(common + " --step 0.1 0.1 --hold 20 --settle 0", true);
  EXPECT_EQ(too_short.exit_code, 2) << too_short.output;
  EXPECT_NE(too_short.output.find("record longer"), std::string::npos) << too_short.output;
}

}  // namespace
}  // namespace neurodmc::testing
