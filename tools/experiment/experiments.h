#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "plant/signal_pattern.h"
#include "tools/config/scenario.h"
#include "tools/experiment/progress.h"

namespace neurodmc::experiment {

/// What an experiment needs besides its scenario.
struct ExperimentContext {
  const config::Scenario* scenario = nullptr;
  std::string folder;  ///< where its CSV and PNG files go (created if missing)
  Progress* progress = nullptr;
  /// Replaces the random training pattern (e.g. from --disturbance-csv).
  std::optional<plant::SignalSchedule> training_pattern;
  bool plots = true;
  /// The key of the result in summary.json (empty: the experiment's own, e.g. "wo").
  std::string name;
};

/// One experiment's result: its summary.json object and its report.md section.
struct ExperimentResult {
  std::string name;  ///< the key in summary.json, e.g. "wb_train"
  nlohmann::json summary;
  std::string report;
};

/// The experiments of the paper. Each one runs in-process, writes its CSV time series and
/// PNG plots into the context's folder, and returns its summary.
ExperimentResult RunTraining(const ExperimentContext& context);        // Figs. 5-7
ExperimentResult RunGeneralization(const ExperimentContext& context);  // Figs. 8a-b
ExperimentResult RunFault(const ExperimentContext& context);           // Fig. 8c
ExperimentResult RunMismatch(const ExperimentContext& context);        // Figs. 8d-f
ExperimentResult RunRandom(const ExperimentContext& context);          // Fig. 9
ExperimentResult RunWilliamsOtto(const ExperimentContext& context);    // Fig. 10

/// Work units (cycles) each experiment reports to the progress bar.
long TrainingUnits(const config::Scenario& scenario);
long GeneralizationUnits(const config::Scenario& scenario);
long FaultUnits(const config::Scenario& scenario);
long MismatchUnits(const config::Scenario& scenario);
long RandomUnits(const config::Scenario& scenario);

}  // namespace neurodmc::experiment
