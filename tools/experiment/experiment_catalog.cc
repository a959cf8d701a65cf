#include "tools/experiment/experiment_catalog.h"

#include <stdexcept>

namespace neurodmc::experiment {

const std::vector<ExperimentEntry>& Experiments() {
  static const std::vector<ExperimentEntry> kEntries{
      {"wb-train", "wb_train", "wood_berry.yaml", RunTraining, TrainingUnits},
      {"wb-generalize", "wb_generalize", "wood_berry.yaml", RunGeneralization, GeneralizationUnits},
      {"wb-fault", "wb_fault", "wood_berry.yaml", RunFault, FaultUnits},
      {"wb-mismatch", "wb_mismatch", "wood_berry.yaml", RunMismatch, MismatchUnits},
      {"wb-random", "wb_random", "wood_berry.yaml", RunRandom, RandomUnits},
      {"wo", "wo", "williams_otto.yaml", RunWilliamsOtto, TrainingUnits},
      // The paper's ±5 kg/s of F_b, with F_a ≥ 0 and a rate limit (controller/LIMITS.md).
      {"wo-paper-range", "wo_paper_range", "williams_otto_paper_range.yaml", RunWilliamsOtto,
       TrainingUnits},
  };
  return kEntries;
}

const ExperimentEntry& FindExperiment(const std::string& name) {
  std::string known;
  for (const ExperimentEntry& entry : Experiments()) {
    if (entry.command == name || entry.key == name) return entry;
    known += (known.empty() ? "" : ", ") + entry.key;
  }
  throw std::invalid_argument("no experiment named '" + name + "' (known: " + known + ")");
}

void OverrideCycles(int cycles, config::Scenario* scenario) {
  scenario->training.cycles = cycles;
  if (scenario->random) scenario->random->cycles = cycles;
}

}  // namespace neurodmc::experiment
