// The external example plant (tools/examples/mixing_tank, built by the fixture against the
// installed IDL, with none of our libraries) in closed loop with neurodmc-controller over
// Fast DDS, in real time at ×3000 (10 ms of wall clock per 30-s sample).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <future>
#include <optional>
#include <string>
#include <vector>

#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

constexpr int kLevel = 0, kTemperature = 1;

std::string Scenario() {
  return std::string(NEURODMC_SOURCE_DIR) + "/tools/examples/mixing_tank/mixing_tank.yaml";
}

struct PlantRun {
  int exit_code = -1;
  nlohmann::json summary;
  std::string log;
};

// A keystore in @p folder with a plant and a controller identity; returns its folder.
std::string MakeKeystore(const std::string& folder) {
  const std::string keystore = folder + "/keystore";
  for (const std::vector<std::string>& step :
       {std::vector<std::string>{"init", keystore},
        std::vector<std::string>{"add", keystore, "tank", "--role", "plant"},
        std::vector<std::string>{"add", keystore, "controller", "--role", "controller"}}) {
    std::vector<std::string> argv{Binary("neurodmc-keystore")};
    argv.insert(argv.end(), step.begin(), step.end());
    process::ChildProcess tool(argv, folder + "/keystore.log");
    const auto code = tool.Wait(60s);
    EXPECT_EQ(code, 0) << ReadFile(folder + "/keystore.log");
  }
  return keystore;
}

// The example plant on `domain`, alone (open loop) or against a neurodmc-controller of
// `kind` (dmc or neural) started beside it and ended by PID; `secured`: both with an
// identity of a keystore made for the run (DDS Security).
PlantRun RunPlant(const std::string& name, int domain, const std::vector<std::string>& extra,
                  const std::string& controller_kind = "", bool secured = false) {
  const std::string folder = TestFolder(name);
  const std::string loop = TestLoopId(name);
  const std::string keystore = secured ? MakeKeystore(folder) : std::string();
  std::optional<process::ChildProcess> controller;
  if (!controller_kind.empty()) {
    std::vector<std::string> argv{Binary("neurodmc-controller"),
                                  "--config",
                                  Scenario(),
                                  "--domain",
                                  std::to_string(domain),
                                  "--loop-id",
                                  loop,
                                  "--kind",
                                  controller_kind,
                                  "--idle-exit",
                                  "30"};
    if (secured) argv.insert(argv.end(), {"--security", keystore + "/controller"});
    controller.emplace(argv, folder + "/controller.log");
  }
  std::vector<std::string> argv{
      MIXING_TANK_PLANT,       "--domain", std::to_string(domain), "--loop-id", loop, "--summary",
      folder + "/summary.json"};
  if (secured) argv.insert(argv.end(), {"--security", keystore + "/tank"});
  argv.insert(argv.end(), extra.begin(), extra.end());
  process::ChildProcess plant(argv, folder + "/plant.log");
  PlantRun run;
  const auto code = plant.Wait(120s);
  run.exit_code = code ? *code : plant.Stop();
  if (controller) controller->Stop();
  run.summary = ReadJson(folder + "/summary.json");
  run.log = ReadFile(folder + "/plant.log") + ReadFile(folder + "/controller.log");
  return run;
}

double Cycle(const nlohmann::json& summary, const char* key, int cycle, int cv) {
  return summary[key][cycle][cv].get<double>();
}

TEST(MixingTankExampleTest, RefusesBadInputWithExitCode2) {
  process::ChildProcess plant({MIXING_TANK_PLANT, "--pattern", "ramp"},
                              TestFolder("bad") + "/plant.log");
  EXPECT_EQ(plant.Wait(10s).value_or(-1), 2);
}

TEST(MixingTankExampleTest, OpenLoopFollowsTheLinearisedModel) {
  // No controller: the flows stay at 50 + 50 L/min. The first step of the pattern (+4 °C of
  // cold supply) moves the temperature by the linearised K = 0.5 with τ = 5 min behind the
  // 1-min sensor delay; the largest error, at the end of the 15-min step, is
  // 0.5 · 4 · (1 − e^(−14/5)). The nonlinear plant is within a few percent of it.
  const PlantRun run =
      RunPlant("open_loop", TestDomain(), {"--open-loop", "--cycles", "1", "--time-scale", "1e6"});
  ASSERT_EQ(run.exit_code, 0) << run.log;
  ASSERT_EQ(run.summary["max_abs_error_per_cycle"].size(), 1u) << run.summary;
  const double linear_peak = 0.5 * 4.0 * (1.0 - std::exp(-14.0 / 5.0));
  EXPECT_NEAR(Cycle(run.summary, "max_abs_error_per_cycle", 0, kTemperature), linear_peak,
              0.03 * linear_peak)
      << run.summary;
  EXPECT_EQ(Cycle(run.summary, "max_abs_error_per_cycle", 0, kLevel), 0.0);  // T_c does not move h
}

TEST(MixingTankExampleTest, ControllerHoldsTheSetPointsAndLearningReducesTheIse) {
  const int cycles = 8;
  const PlantRun open_loop =
      RunPlant("reference", TestDomain(), {"--open-loop", "--cycles", "1", "--time-scale", "1e6"});
  ASSERT_EQ(open_loop.exit_code, 0) << open_loop.log;
  ASSERT_EQ(open_loop.summary["ise_per_cycle"].size(), 1u) << open_loop.summary;
  // DMC alone (feedback only, the same error cycle after cycle) on a domain of its own,
  // beside the neural loop: both mostly wait on their periods. This one is secured: the
  // example follows the contract's security section with nothing of ours linked.
  std::future<PlantRun> dmc_run = std::async(std::launch::async, [] {
    return RunPlant("dmc", TestDomain(1), {"--cycles", "2", "--time-scale", "3000"}, "dmc",
                    /*secured=*/true);
  });
  const PlantRun neural =
      RunPlant("neural", TestDomain(2),
               {"--cycles", std::to_string(cycles), "--time-scale", "3000"}, "neural");
  const PlantRun dmc = dmc_run.get();
  ASSERT_EQ(dmc.exit_code, 0) << dmc.log;
  ASSERT_EQ(dmc.summary["ise_per_cycle"].size(), 2u) << dmc.summary;
  EXPECT_NE(dmc.log.find("DDS Security: CN=controller"), std::string::npos) << dmc.log;
  ASSERT_EQ(neural.exit_code, 0) << neural.log;
  ASSERT_EQ(neural.summary["ise_per_cycle"].size(), static_cast<std::size_t>(cycles))
      << neural.summary;
  const int last = cycles - 1;

  // Held at the set points: the temperature's mean error well below the disturbance's own
  // effect, and the level (which the disturbance does not move) within a centimetre.
  const double open_loop_error =
      Cycle(open_loop.summary, "mean_abs_error_per_cycle", 0, kTemperature);
  EXPECT_LT(Cycle(dmc.summary, "mean_abs_error_per_cycle", 1, kTemperature), 0.5 * open_loop_error)
      << dmc.summary;
  EXPECT_LT(Cycle(neural.summary, "mean_abs_error_per_cycle", last, kTemperature),
            0.25 * open_loop_error)
      << neural.summary;
  EXPECT_LT(Cycle(neural.summary, "mean_abs_error_per_cycle", last, kLevel), 0.01)
      << neural.summary;

  // Learning: without the network the ISE stays; with it, the better of the last two cycles
  // (one may be disturbed by wall-clock timing on a shared machine) is well below the first.
  const double dmc_first = Cycle(dmc.summary, "ise_per_cycle", 0, kTemperature);
  EXPECT_GT(Cycle(dmc.summary, "ise_per_cycle", 1, kTemperature), 0.8 * dmc_first) << dmc.summary;
  const double first = Cycle(neural.summary, "ise_per_cycle", 0, kTemperature);
  const double best_late = std::min(Cycle(neural.summary, "ise_per_cycle", last - 1, kTemperature),
                                    Cycle(neural.summary, "ise_per_cycle", last, kTemperature));
  EXPECT_LT(best_late, 0.3 * first) << neural.summary;
  EXPECT_EQ(neural.summary["malformed_controls"].get<long>(), 0);

  // Timing is a benchmark, not a verdict.
  std::printf(
      "[ bench ] open-loop ISE %.3f, DMC %.3f, neural first %.3f, best of last two %.3f "
      "degC2.min; late controls %ld, missing %ld of %ld\n",
      Cycle(open_loop.summary, "ise_per_cycle", 0, kTemperature), dmc_first, first, best_late,
      neural.summary["late_controls"].get<long>(), neural.summary["missing_controls"].get<long>(),
      neural.summary["samples"].get<long>());
}

}  // namespace
}  // namespace neurodmc::testing
