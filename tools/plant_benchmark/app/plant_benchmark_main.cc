// neurodmc-plant-benchmark: a seeded benchmark of random FOPDT plants (issue 11), in-process.
//
//   --seed → plant seeds → RandomPlant → DIR/plants/NNN/{plant,scenario}.yaml
//          → LoadScenario → { DMC alone, feedforward DMC, DMC + NN } ⇄ plant simulator
//          → DIR/results.csv, table.md, summary.json, distribution.png, learning_curve.png
//
// Exit codes: 0 the run completed (whatever the goal), 1 the goal was missed with
// --require-goal, or a failure outside the plants' runs, 2 a bad command line.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "tools/plant_benchmark/benchmark_report.h"
#include "tools/plant_benchmark/plant_benchmark.h"
#include "tools/process/process_support.h"

namespace {

namespace pb = neurodmc::plant_benchmark;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Draws seeded random stable FOPDT plants (2x2 to 4x4, 1 to 3 measured disturbances, "
      "cond(G(0)) in [1, 100]), tunes a DMC for each by a fixed rule, and compares DMC alone, "
      "feedforward DMC and DMC + the network trained for --cycles cycles on an unseen pattern. "
      "Writes DIR/plants/NNN/{plant,scenario}.yaml, results.csv, table.md, summary.json and "
      "distribution.png. The scenarios' learner section is `learner: {}` (the defaults) unless "
      "--hand-scales or --learner-yaml say otherwise."};
  pb::BenchmarkOptions options;
  options.out = "out/plant-benchmark";
  bool quiet = false;
  bool no_plots = false;
  bool require_goal = false;
  app.add_option("--plants", options.plants, "how many plants")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", options.seed, "the benchmark's seed (each plant's is derived from it)")
      ->capture_default_str();
  app.add_option("--cycles", options.cycles, "training cycles of the network")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--out", options.out, "folder for the results")->capture_default_str();
  app.add_option("--first", options.first, "run only the first K plants (a subset)")
      ->check(CLI::PositiveNumber);
  app.add_option("--plant", options.only,
                 "run only this plant index (0-based; repeat for more), e.g. to debug one")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--hand-scales", options.learner.hand_scales,
               "write a whole learner section with scales computed from each plant "
               "(output_scale from G(0)^-1 G_d(0), disturbance_scale the amplitude, eta 0.01) "
               "instead of `learner: {}`");
  app.add_option("--learner-yaml", options.learner.extra_yaml,
                 "learner keys as a YAML map, merged over the section, e.g. "
                 "'{learning_rate: 0.02, hidden_layers: [8]}'");
  app.add_option("--goal-ratio", options.goal.ratio, "NN/DMC a plant must reach")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--goal-fraction", options.goal.fraction,
                 "the fraction of the plants that must reach it")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--require-goal", require_goal, "exit 1 when the goal is missed");
  app.add_flag("--no-plots", no_plots, "write CSV, Markdown and JSON only");
  app.add_flag("--quiet", quiet, "no progress bar");
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  for (const int index : options.only) {
    if (index >= options.plants) {
      std::cerr << "neurodmc-plant-benchmark: --plant " << index << " is not below --plants "
                << options.plants << "\n";
      return neurodmc::process::kExitBadConfig;
    }
  }
  // A bad --learner-yaml is a bad command line, not fifty failed plants.
  try {
    const pb::RandomPlant plant = pb::MakeRandomPlant(pb::PlantSeed(options.seed, 0));
    (void)pb::LearnerYaml(plant, pb::ChooseSettings(plant, options.cycles), options.learner);
  } catch (const std::invalid_argument& e) {
    std::cerr << "neurodmc-plant-benchmark: --learner-yaml: " << e.what() << "\n";
    return neurodmc::process::kExitBadConfig;
  }

  return neurodmc::process::RunProcess("neurodmc-plant-benchmark", [&]() {
    std::filesystem::create_directories(options.out);
    const std::vector<int> selected = pb::SelectedPlants(options);
    neurodmc::experiment::Progress progress(
        static_cast<long>(selected.size()) * (options.cycles + 1), !quiet);
    options.progress = &progress;
    const pb::BenchmarkRun run = pb::RunBenchmark(options);
    pb::WriteReport(run, {&options, neurodmc::process::ShellCommandLine(argc, argv), !no_plots},
                    options.out);
    std::cerr << "\n";
    for (const pb::PlantResult& p : run.plants) {
      if (!p.ok()) std::cerr << "plant " << p.index << " failed: " << p.error << "\n";
    }
    std::printf("%s\n", pb::Verdict(run.summary, options.goal).c_str());
    std::printf("%zu plants in %.1f s; table: %s/table.md, summary: %s/summary.json\n",
                run.plants.size(), run.seconds, options.out.c_str(), options.out.c_str());
    return require_goal && !run.summary.goal_met ? neurodmc::process::kExitFailure
                                                 : neurodmc::process::kExitOk;
  });
}
