// neurodmc-experiment: the paper's experiments, in-process.
//
//   scenario YAML → Scenario → { plant simulator ⇄ DMC + NN } per experiment
//                 → DIR/<experiment>/*.csv, *.png → DIR/report.md, DIR/summary.json
//
// Exit codes: 0 done, 1 a run failed, 2 bad configuration or command line.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <thread>

#include "tools/config/config_node.h"
#include "tools/experiment/experiment_catalog.h"
#include "tools/experiment/parallel_jobs.h"
#include "tools/metrics/atomic_file.h"
#include "tools/process/process_support.h"

namespace {

using neurodmc::config::Scenario;
using neurodmc::experiment::ExperimentContext;
using neurodmc::experiment::ExperimentEntry;
using neurodmc::experiment::ExperimentResult;
using neurodmc::experiment::Experiments;

std::string ScenarioFolder() {
  if (const char* dir = std::getenv("NEURODMC_SCENARIO_DIR")) return dir;
  return std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios";
}

// summary.json and report.md gather every experiment ever run into DIR, so that running
// the subcommands one by one adds up to the same files as `all`.
void WriteSummaries(const std::string& out, const std::vector<ExperimentResult>& results) {
  nlohmann::json summary;
  const std::string summary_path = out + "/summary.json";
  if (std::ifstream in(summary_path); in) {
    try {
      in >> summary;
    } catch (const nlohmann::json::exception&) {
      spdlog::warn("{} was not valid JSON; starting it afresh", summary_path);
      summary = nlohmann::json::object();
    }
  }
  summary["generator"] = "neurodmc-experiment";
  for (const ExperimentResult& r : results) {
    summary["experiments"][r.name] = r.summary;
    neurodmc::metrics::WriteTextFile(out + "/" + r.name + "/report_section.md", r.report);
  }
  neurodmc::metrics::WriteTextFile(summary_path, summary.dump(2) + "\n");

  std::string report =
      "# neurodmc: Lee & Park (1992) reproduced\n\nMade by `neurodmc-experiment`. Every number "
      "is also in `summary.json`; every curve in the CSV files beside each plot.\n\n";
  for (const ExperimentEntry& entry : Experiments()) {
    std::ifstream in(out + "/" + entry.key + "/report_section.md");
    if (in) report.append(std::istreambuf_iterator<char>(in), {});
  }
  neurodmc::metrics::WriteTextFile(out + "/report.md", report);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Runs the experiments of Lee & Park (1992) in-process and writes CSV time series, "
      "PNG plots, report.md and summary.json."};
  app.require_subcommand(1, 1);
  app.fallthrough();  // options may stand before or after the subcommand
  std::string out = "out/experiments";
  std::string scenario_path;
  std::string disturbance_csv;
  int cycles = 0;
  bool no_plots = false;
  bool quiet = false;
  int jobs_wanted = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  app.add_option("--out", out, "folder for the results")->capture_default_str();
  app.add_option("--scenario", scenario_path,
                 "scenario YAML (default: tools/scenarios/wood_berry.yaml for wb-*, "
                 "williams_otto.yaml for wo)")
      ->check(CLI::ExistingFile);
  app.add_option("--disturbance-csv", disturbance_csv,
                 "training pattern from CSV (time, one column per disturbance, optional set "
                 "points) instead of the random steps")
      ->check(CLI::ExistingFile);
  app.add_option("--cycles", cycles, "override the number of training/random cycles")
      ->check(CLI::PositiveNumber);
  app.add_flag("--no-plots", no_plots, "write CSV and JSON only");
  app.add_flag("--quiet", quiet, "no progress bar");
  app.add_option("--jobs", jobs_wanted, "experiments run at once (default: one per core)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  for (const ExperimentEntry& entry : Experiments()) {
    app.add_subcommand(entry.command, "the " + entry.key + " experiment");
  }
  app.add_subcommand("all", "every experiment above");
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  const std::string command = app.get_subcommands().front()->get_name();

  std::vector<const ExperimentEntry*> chosen;
  for (const ExperimentEntry& entry : Experiments()) {
    if (command == "all" || command == entry.command) chosen.push_back(&entry);
  }
  try {
    // Load and check every scenario before any work starts.
    std::map<std::string, Scenario> scenarios;
    std::map<std::string, std::optional<neurodmc::plant::SignalSchedule>> patterns;
    long total_units = 0;
    for (const ExperimentEntry* entry : chosen) {
      const std::string path =
          scenario_path.empty() ? ScenarioFolder() + "/" + entry->scenario : scenario_path;
      if (!scenarios.count(path)) {
        Scenario scenario = neurodmc::config::LoadScenario(path);
        if (cycles > 0) neurodmc::experiment::OverrideCycles(cycles, &scenario);
        if (!disturbance_csv.empty()) {
          patterns[path] = neurodmc::plant::ReadPatternCsv(
              disturbance_csv, scenario.plant.sample_time, scenario.plant.num_disturbances(),
              scenario.plant.num_outputs());
        }
        scenarios.emplace(path, std::move(scenario));
      }
      total_units += entry->units(scenarios.at(path));
    }
    std::filesystem::create_directories(out);
    neurodmc::experiment::Progress progress(total_units, !quiet);
    // The experiments share only const inputs and the progress bar, and each writes its own
    // folder, so they run side by side.
    std::vector<ExperimentResult> results(chosen.size());
    std::vector<std::function<void()>> jobs;
    std::vector<long> costs;
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      const ExperimentEntry* entry = chosen[i];
      const std::string path =
          scenario_path.empty() ? ScenarioFolder() + "/" + entry->scenario : scenario_path;
      ExperimentContext context{&scenarios.at(path), out + "/" + entry->key,
                                &progress,           patterns[path],
                                !no_plots,           entry->key};
      jobs.emplace_back([entry, context, &results, i] { results[i] = entry->run(context); });
      costs.push_back(entry->units(scenarios.at(path)));
    }
    try {
      neurodmc::experiment::RunParallelJobs(jobs, costs, jobs_wanted);
    } catch (...) {
      // The experiments that finished keep their place in summary.json and report.md.
      std::vector<ExperimentResult> finished;
      for (ExperimentResult& r : results) {
        if (!r.name.empty()) finished.push_back(std::move(r));
      }
      WriteSummaries(out, finished);
      throw;
    }
    WriteSummaries(out, results);
  } catch (const neurodmc::config::ConfigError& e) {
    std::cerr << "\nneurodmc-experiment: configuration error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "\nneurodmc-experiment: failed: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "\n";
  std::cout << "report:  " << out << "/report.md\nsummary: " << out << "/summary.json\n";
  for (const ExperimentEntry* entry : chosen) {
    std::cout << "plots:   " << out << "/" << entry->key << "/*.png\n";
  }
  return 0;
}
