#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "tools/experiment/progress.h"
#include "tools/plant_benchmark/benchmark_scenario.h"
#include "tools/plant_benchmark/random_plant.h"

namespace neurodmc::plant_benchmark {

/// The goal of issue 11: at least `fraction` of the plants reach NN/DMC ≤ `ratio`, and no
/// plant ends worse than DMC alone (NN/DMC ≤ 1).
struct BenchmarkGoal {
  double ratio = 0.5;
  double fraction = 0.9;
};

struct BenchmarkOptions {
  int plants = 50;
  std::uint64_t seed = 1;
  int cycles = 40;         ///< training cycles of the network
  int first = 0;           ///< > 0: only the first `first` plants
  std::vector<int> only;   ///< not empty: only these plant indices (0-based)
  std::string out;         ///< DIR: plants/NNN/{plant,scenario}.yaml go here
  LearnerSection learner;  ///< default: `learner: {}`
  RandomPlantRanges ranges;
  BenchmarkGoal goal;
  /// A draw is kept when DMC alone controls it: its ISE on the training pattern at most this
  /// × the uncontrolled plant's (MVs held). Otherwise the index draws again (DrawSeed).
  double max_dmc_over_uncontrolled = 0.5;
  int max_draws = 10;  ///< draws per plant before it is reported as failed
  experiment::Progress* progress = nullptr;
};

/// A draw that DMC alone did not control (BenchmarkOptions::max_dmc_over_uncontrolled).
struct RejectedDraw {
  int draw = 0;
  std::uint64_t seed = 0;
  double condition = 0.0;
  double dmc_over_uncontrolled = 0.0;
};

/// One plant's run. ISEs are totals over the CVs; on the unseen pattern unless named
/// training.
struct PlantResult {
  int index = 0;
  std::uint64_t seed = 0;
  int size = 0;
  int num_disturbances = 0;
  double condition = 0.0;  ///< cond(G(0)), as drawn
  BenchmarkSettings settings;
  std::string error;  ///< why the plant did not run (empty: it did)

  double dmc_ise = 0.0;  ///< DMC alone
  double ff_ise = 0.0;   ///< feedforward DMC
  double nn_ise = 0.0;   ///< DMC + the network trained for `cycles`, learning off
  double ff_ratio = 0.0;
  double nn_ratio = 0.0;  ///< the benchmark's measure: nn_ise / dmc_ise
  /// DMC alone on the training pattern in its periodic regime (the second pass).
  double dmc_training_ise = 0.0;
  double dmc_first_training_ise = 0.0;     ///< its first pass, from rest
  double uncontrolled_training_ise = 0.0;  ///< the MVs held, periodic regime
  std::vector<double> training_ise;        ///< DMC + NN, learning, per training cycle
  int worse_training_cycles = 0;           ///< training cycles with ISE > dmc_training_ise
  bool learning_paused = false;            ///< the learning supervisor rolled back and paused
  std::vector<RejectedDraw> rejected;      ///< the draws before the kept one

  double dmc_over_uncontrolled() const { return dmc_training_ise / uncontrolled_training_ise; }

  bool ok() const { return error.empty(); }
  bool reaches_ratio(const BenchmarkGoal& goal) const { return ok() && nn_ratio <= goal.ratio; }
  bool not_worse() const { return ok() && nn_ratio <= 1.0; }
  bool passes(const BenchmarkGoal& goal) const { return reaches_ratio(goal) && not_worse(); }
};

struct BenchmarkSummary {
  int plants = 0;                        ///< plants run (failed ones included)
  int failed = 0;                        ///< plants that did not run; they count against the goal
  double fraction_reaching_ratio = 0.0;  ///< of all plants, failed ones included
  int worse_than_dmc = 0;                ///< plants that ran and ended with NN/DMC > 1
  double worst_nn_ratio = 0.0;
  double median_nn_ratio = 0.0;
  double median_ff_ratio = 0.0;
  int plants_worse_in_training = 0;  ///< with at least one training cycle above DMC alone
  int rejected_draws = 0;            ///< draws DMC alone did not control, over all plants
  bool goal_met = false;
};

struct BenchmarkRun {
  std::vector<PlantResult> plants;
  BenchmarkSummary summary;
  double seconds = 0.0;  ///< wall time of the runs
};

/// Which plant indices the options select, in order.
std::vector<int> SelectedPlants(const BenchmarkOptions& options);

/// The seed of draw @p draw of plant @p index: PlantSeed(base, index) first, then
/// PlantSeed(that, draw).
std::uint64_t DrawSeed(std::uint64_t base_seed, int index, int draw);

/// Draws plant @p index (draw @p draw) of the options' seed and writes `plant.yaml` and
/// `scenario.yaml` into @p folder (created). Returns the scenario's path.
/// @throws std::exception when the plant cannot be drawn or written.
std::string WritePlant(int index, int draw, const BenchmarkOptions& options,
                       const std::string& folder, PlantResult* result);

/// The measurements of one scenario file, as neurodmc-experiment's wb-generalize takes them
/// (tools/experiment/experiments.cc): DMC alone and feedforward DMC from rest on the unseen
/// pattern; the network trained on the training pattern for the scenario's cycles, learning
/// on, then from rest on the unseen pattern with learning off. First, DMC alone and the
/// uncontrolled plant on the training pattern: when DMC alone's ISE there is not at most
/// @p max_dmc_over_uncontrolled × the uncontrolled one, nothing more runs and it returns false.
/// @throws config::ConfigError for a bad scenario, std::runtime_error for a failed run.
bool RunScenario(const std::string& scenario_path, PlantResult* result,
                 experiment::Progress* progress = nullptr,
                 double max_dmc_over_uncontrolled = std::numeric_limits<double>::infinity());

/// Every selected plant: drawn until DMC alone controls it, written, then run. A plant that
/// fails is reported in its result's error; the run goes on.
BenchmarkRun RunBenchmark(const BenchmarkOptions& options);

BenchmarkSummary Summarize(const std::vector<PlantResult>& plants, const BenchmarkGoal& goal);

/// The folder of plant @p index under DIR: DIR/plants/NNN.
std::string PlantFolder(const std::string& out, int index);

}  // namespace neurodmc::plant_benchmark
