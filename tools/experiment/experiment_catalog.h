#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tools/config/scenario.h"
#include "tools/experiment/experiments.h"

namespace neurodmc::experiment {

/// One experiment as the command line and the Python module name it.
struct ExperimentEntry {
  std::string command;   ///< the subcommand, e.g. wb-train
  std::string key;       ///< the summary.json key, e.g. wb_train
  std::string scenario;  ///< the default scenario file (tools/scenarios/)
  std::function<ExperimentResult(const ExperimentContext&)> run;
  std::function<long(const config::Scenario&)> units;
};

/// Every experiment of the paper, in report order.
const std::vector<ExperimentEntry>& Experiments();

/// The entry whose command or key is @p name.
/// @throws std::invalid_argument naming the known experiments when there is none.
const ExperimentEntry& FindExperiment(const std::string& name);

/// Sets the training (and random) cycles of @p scenario, as --cycles does.
void OverrideCycles(int cycles, config::Scenario* scenario);

}  // namespace neurodmc::experiment
