#include "plant/app/plant_setup.h"

#include "tools/config/config_node.h"
#include "tools/config/plant_scenario.h"
#include "tools/process/process_support.h"

namespace neurodmc::plant {

PlantSetup LoadPlantSetup(const PlantRunOptions& options, int substeps) {
  const config::PlantScenario scenario = config::LoadPlantScenario(options.common.config);
  PlantSetup setup;
  setup.plant_file =
      options.plant_file.empty() ? scenario.plant : config::LoadPlantFile(options.plant_file);
  if (substeps > 1 && options.lockstep) {
    throw config::ConfigError("--substeps", "",
                              "publishing between control samples needs real time, not --lockstep");
  }
  // The simulator advances, and publishes, `substeps` times per sample of the scenario.
  config::PlantFile simulated = setup.plant_file;
  simulated.sample_time = setup.plant_file.sample_time / substeps;
  setup.plant = config::MakePlant(simulated);
  setup.schedule = std::make_unique<RunSchedule>(scenario, ParsePatternKind(options.pattern),
                                                 options.pattern_csv);
  setup.cycles = options.cycles > 0 ? options.cycles : scenario.training.cycles;
  setup.run.samples = options.samples > 0
                          ? options.samples
                          : static_cast<long>(setup.cycles) * setup.schedule->cycle_samples();
  setup.run.substeps = substeps;
  setup.run.tick_seconds = simulated.sample_time *
                           process::SecondsPerTimeUnit(setup.plant_file.time_unit) /
                           options.time_scale;
  const auto steady = config::SteadyStateOf(setup.plant_file);
  setup.steady = {steady.outputs, steady.inputs, steady.disturbances};
  return setup;
}

}  // namespace neurodmc::plant
