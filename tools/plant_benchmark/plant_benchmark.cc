#include "tools/plant_benchmark/plant_benchmark.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <stdexcept>

#include "plant/signal_pattern.h"
#include "tools/config/scenario.h"
#include "tools/experiment/closed_loop.h"
#include "tools/metrics/atomic_file.h"
#include "tools/metrics/cycle_accumulator.h"

namespace neurodmc::plant_benchmark {

namespace {

using config::ControllerKind;

plant::SignalSchedule Pattern(const config::Scenario& s, std::uint64_t seed) {
  return plant::MakeTrainingPattern({s.SamplesIn(s.training.cycle_duration), s.training.steps,
                                     s.training.disturbance_amplitude, seed},
                                    s.plant.num_outputs());
}

experiment::ClosedLoop MakeLoop(const config::Scenario& s,
                                const controller::StepResponseModel& model, ControllerKind kind) {
  return experiment::ClosedLoop(config::MakePlant(s.plant),
                                config::BuildController(s, model, kind));
}

// As wb-generalize tests: plant and controller back to rest (the weights stay), learning off.
double FromRest(experiment::ClosedLoop& loop, const plant::SignalSchedule& pattern) {
  loop.plant().Reset();
  loop.controller().Reset();
  return loop.RunCycle(pattern, false).Total();
}

// The plant with its MVs held at the operating point, in its periodic regime: what the
// disturbances alone cost, the scale that says whether DMC alone controls at all.
double UncontrolledIse(const config::Scenario& s, const plant::SignalSchedule& pattern) {
  const auto simulator = config::MakePlant(s.plant);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(simulator->num_inputs());
  metrics::CycleAccumulator cycle(simulator->num_outputs(), simulator->num_inputs(),
                                  simulator->sample_time());
  const Eigen::VectorXd no_move = Eigen::VectorXd::Zero(simulator->num_inputs());
  for (int pass = 0; pass < 2; ++pass) {
    cycle.Reset();
    for (int k = 0; k < pattern.num_samples(); ++k) {
      cycle.Add(simulator->output(), pattern.setpoint.row(k).transpose(), no_move);
      if (simulator->Advance(u, pattern.disturbance.row(k).transpose()) !=
          plant::AdvanceStatus::kOk) {
        throw std::runtime_error("the plant failed to advance at sample " + std::to_string(k) +
                                 " with its MVs held");
      }
    }
  }
  return cycle.Stats().Total();
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

std::string PlantFolder(const std::string& out, int index) {
  char name[16];
  std::snprintf(name, sizeof name, "%03d", index);
  return out + "/plants/" + name;
}

std::vector<int> SelectedPlants(const BenchmarkOptions& options) {
  std::vector<int> selected;
  for (int i = 0; i < options.plants; ++i) {
    if (options.first > 0 && i >= options.first) break;
    if (!options.only.empty() &&
        std::find(options.only.begin(), options.only.end(), i) == options.only.end()) {
      continue;
    }
    selected.push_back(i);
  }
  return selected;
}

std::uint64_t DrawSeed(std::uint64_t base_seed, int index, int draw) {
  const std::uint64_t first = PlantSeed(base_seed, index);
  return draw == 0 ? first : PlantSeed(first, draw);
}

std::string WritePlant(int index, int draw, const BenchmarkOptions& options,
                       const std::string& folder, PlantResult* result) {
  result->index = index;
  result->seed = DrawSeed(options.seed, index, draw);
  const RandomPlant plant = MakeRandomPlant(result->seed, options.ranges);
  result->size = plant.size;
  result->num_disturbances = plant.num_disturbances;
  result->condition = plant.condition;
  result->settings = ChooseSettings(plant, options.cycles);
  std::filesystem::create_directories(folder);
  metrics::WriteTextFile(folder + "/plant.yaml", PlantFileYaml(plant));
  std::string scenario = folder + "/scenario.yaml";
  metrics::WriteTextFile(
      scenario, ScenarioYaml(plant, result->settings,
                             LearnerYaml(plant, result->settings, options.learner), "plant.yaml"));
  return scenario;
}

bool RunScenario(const std::string& scenario_path, PlantResult* result,
                 experiment::Progress* progress, double max_dmc_over_uncontrolled) {
  const config::Scenario s = config::LoadScenario(scenario_path);
  const controller::StepResponseModel model = config::BuildModel(s);
  const plant::SignalSchedule training = Pattern(s, s.training.seed);
  const plant::SignalSchedule unseen = Pattern(s, s.generalization_seed);
  const std::string label = "plant " + std::to_string(result->index);

  // The baselines: DMC alone in its periodic regime on the training pattern (what a
  // training cycle is compared with), then each from rest on the unseen pattern.
  experiment::ClosedLoop dmc = MakeLoop(s, model, ControllerKind::kDmc);
  result->dmc_first_training_ise = dmc.RunCycle(training, false).Total();
  result->dmc_training_ise = dmc.RunCycle(training, false).Total();
  result->uncontrolled_training_ise = UncontrolledIse(s, training);
  // Not (a > b): a NaN or an infinite ISE is no control either.
  if (!(result->dmc_over_uncontrolled() <= max_dmc_over_uncontrolled)) return false;
  result->dmc_ise = FromRest(dmc, unseen);
  experiment::ClosedLoop ffdmc = MakeLoop(s, model, ControllerKind::kFeedforwardDmc);
  result->ff_ise = FromRest(ffdmc, unseen);
  if (progress) progress->Advance(label + ": baselines");

  experiment::ClosedLoop neural = MakeLoop(s, model, ControllerKind::kNeuralDmc);
  result->training_ise.clear();
  result->worse_training_cycles = 0;
  for (int cycle = 0; cycle < s.training.cycles; ++cycle) {
    result->training_ise.push_back(neural.RunCycle(training, true).Total());
    if (result->training_ise.back() > result->dmc_training_ise) ++result->worse_training_cycles;
    if (progress) {
      progress->Advance(label + ": cycle " + std::to_string(cycle + 1) + "/" +
                        std::to_string(s.training.cycles));
    }
  }
  result->learning_paused = neural.controller().learning_paused();
  result->nn_ise = FromRest(neural, unseen);
  result->ff_ratio = result->ff_ise / result->dmc_ise;
  result->nn_ratio = result->nn_ise / result->dmc_ise;
  return true;
}

namespace {

// One plant: draws until DMC alone controls the draw, keeping each rejected draw's files in
// rejected-<draw>/ beside the kept one.
PlantResult RunPlant(int index, const BenchmarkOptions& options) {
  PlantResult result;
  result.index = index;
  std::vector<RejectedDraw> rejected;
  const std::string folder = PlantFolder(options.out, index);
  try {
    for (int draw = 0;; ++draw) {
      result = PlantResult{};
      const std::string scenario = WritePlant(index, draw, options, folder, &result);
      if (RunScenario(scenario, &result, options.progress, options.max_dmc_over_uncontrolled)) {
        break;
      }
      rejected.push_back({draw, result.seed, result.condition, result.dmc_over_uncontrolled()});
      const std::string aside = folder + "/rejected-" + std::to_string(draw);
      std::filesystem::create_directories(aside);
      for (const char* file : {"/plant.yaml", "/scenario.yaml"}) {
        std::filesystem::rename(folder + file, aside + file);
      }
      if (draw + 1 >= options.max_draws) {
        result.error = "DMC alone did not control any of " + std::to_string(options.max_draws) +
                       " draws (ISE above " + std::to_string(options.max_dmc_over_uncontrolled) +
                       " x the uncontrolled plant's)";
        break;
      }
    }
  } catch (const std::exception& e) {
    result.error = e.what();
    if (result.error.empty()) result.error = "unknown error";
  }
  result.rejected = std::move(rejected);
  return result;
}

}  // namespace

BenchmarkRun RunBenchmark(const BenchmarkOptions& options) {
  BenchmarkRun run;
  const auto start = std::chrono::steady_clock::now();
  for (const int index : SelectedPlants(options)) run.plants.push_back(RunPlant(index, options));
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.summary = Summarize(run.plants, options.goal);
  return run;
}

BenchmarkSummary Summarize(const std::vector<PlantResult>& plants, const BenchmarkGoal& goal) {
  BenchmarkSummary s;
  s.plants = static_cast<int>(plants.size());
  std::vector<double> nn, ff;
  int reaching = 0;
  for (const PlantResult& p : plants) {
    if (!p.ok()) {
      ++s.failed;
      continue;
    }
    nn.push_back(p.nn_ratio);
    ff.push_back(p.ff_ratio);
    if (p.reaches_ratio(goal)) ++reaching;
    if (!p.not_worse()) ++s.worse_than_dmc;
    if (p.worse_training_cycles > 0) ++s.plants_worse_in_training;
  }
  for (const PlantResult& p : plants) s.rejected_draws += static_cast<int>(p.rejected.size());
  s.fraction_reaching_ratio = s.plants ? static_cast<double>(reaching) / s.plants : 0.0;
  s.worst_nn_ratio = nn.empty() ? 0.0 : *std::max_element(nn.begin(), nn.end());
  s.median_nn_ratio = Median(nn);
  s.median_ff_ratio = Median(ff);
  s.goal_met = s.plants > 0 && s.failed == 0 && s.worse_than_dmc == 0 &&
               s.fraction_reaching_ratio >= goal.fraction;
  return s;
}

}  // namespace neurodmc::plant_benchmark
