// neurodmc-bench-core: the costs of the real-time path, one sample at a time.
#include <benchmark/benchmark.h>

#include "controller/neural_dmc.h"
#include "plant/transfer_function_plant.h"
#include "tools/config/scenario.h"
#include "tools/modeling/plant_step_response.h"

namespace {

using neurodmc::controller::Dmc;
using neurodmc::controller::NeuralDmc;

neurodmc::plant::TransferFunctionMatrix WoodBerry() {
  return neurodmc::plant::TransferFunctionMatrix(2, 2, 1,
                                                 {{12.8, 16.7, 1.0},
                                                  {-18.9, 21.0, 3.0},
                                                  {3.8, 14.9, 8.0},
                                                  {6.6, 10.9, 7.0},
                                                  {-19.8, 14.4, 3.0},
                                                  {4.9, 13.2, 3.0}});
}

// Steps @p controller with changing measurements, learning on; with @p prepare_off_the_clock
// NeuralDmc::PrepareNextStep runs between the steps, untimed.
void RunSteps(benchmark::State& state, NeuralDmc& controller, bool prepare_off_the_clock) {
  auto action = controller.MakeControlStep();
  Eigen::VectorXd y = Eigen::Vector2d(0.1, -0.05);
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.2);
  const Eigen::VectorXd r = Eigen::Vector2d::Zero();
  for (auto _ : state) {
    benchmark::DoNotOptimize(controller.Step(y, d, r, true, &action));
    benchmark::DoNotOptimize(action.u.data());
    y *= -1.0;  // keep the inputs changing so nothing settles into a trivial case
    if (prepare_off_the_clock) {
      state.PauseTiming();
      controller.PrepareNextStep();
      state.ResumeTiming();
    }
  }
}

// One Wood-Berry control step as the paper runs it: DMC (P = 40, N = 5, model horizon 200)
// with the ΔU_m/ΔU_d split, one learning step of the 4-10-2 network, and its forward pass.
void BM_WoodBerryControlStep(benchmark::State& state) {
  Dmc dmc(neurodmc::modeling::SampleStepResponse(WoodBerry(), 3.0, 200),
          {40, 5, Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(1.0, 1.0)});
  neurodmc::learner::Mlp network({4, 10, 2});
  network.InitializeRandom(1, 0.01);
  neurodmc::learner::DisturbanceErrorLearner learner(
      std::move(network), neurodmc::learner::Bpp({{0, 1, 2, 3}, Eigen::VectorXd::Constant(1, 0.5)}),
      {0.01, Eigen::Vector2d(0.3, 0.3)});
  NeuralDmc controller(std::move(dmc), std::move(learner));
  RunSteps(state, controller, false);
}
BENCHMARK(BM_WoodBerryControlStep);

// One Wood-Berry control step as neurodmc-controller runs it on the shipped scenario
// (tools/scenarios/wood_berry.yaml): the filtered update, the BPP window and the scales the
// model chooses (tools/config/KEYS.md), learning on. What the paper's step above costs is
// the floor; this is what a user's loop costs.
void BM_WoodBerryShippedDefaultsStep(benchmark::State& state) {
  const neurodmc::config::Scenario scenario = neurodmc::config::LoadScenario(
      std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/wood_berry.yaml");
  NeuralDmc controller =
      neurodmc::config::BuildController(scenario, neurodmc::config::BuildModel(scenario),
                                        neurodmc::config::ControllerKind::kNeuralDmc);
  RunSteps(state, controller, state.range(0) != 0);
}
// /0: the whole step; /1: the answer's path, with what the controller computes after the
// answer is sent (NeuralDmc::PrepareNextStep) done off the clock.
BENCHMARK(BM_WoodBerryShippedDefaultsStep)->Arg(0)->Arg(1);

// One 3-min sample of the exact Wood-Berry plant.
void BM_WoodBerryPlantSample(benchmark::State& state) {
  neurodmc::plant::TransferFunctionPlant plant(WoodBerry(), 3.0);
  Eigen::VectorXd u = Eigen::Vector2d(0.1, -0.1);
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.2);
  for (auto _ : state) {
    benchmark::DoNotOptimize(plant.Advance(u, d));
    benchmark::DoNotOptimize(plant.output().data());
    u *= -1.0;
  }
}
BENCHMARK(BM_WoodBerryPlantSample);

}  // namespace
