#pragma once

#include <memory>

#include "plant/app/plant_run_options.h"
#include "plant/app/run_schedule.h"
#include "plant/app/simulated_plant_source.h"
#include "plant/plant.h"
#include "tools/config/plant_file.h"

namespace neurodmc::plant {

/// What a simulated plant process runs, read from its options: the plant file, a fresh
/// simulator, the schedule, the steady state and the run's layout. Everything that can be
/// wrong with the configuration fails here, before any DDS entity exists.
struct PlantSetup {
  config::PlantFile plant_file;  ///< the scenario's, or --plant's; at its own sample time
  std::unique_ptr<Plant> plant;  ///< advances by plant_file.sample_time / substeps
  std::unique_ptr<RunSchedule> schedule;
  SteadyState steady;  ///< the plant file's steady state: wire = steady + deviation
  SimulatedRun run;
  int cycles = 0;  ///< cycles of the schedule (--cycles, or the scenario's)
};

/// @p substeps: publications per scheduled sample (neurodmc-plant --substeps).
/// @throws config::ConfigError for a bad scenario, plant file or option (substeps need real
///         time, not lockstep).
PlantSetup LoadPlantSetup(const PlantRunOptions& options, int substeps = 1);

}  // namespace neurodmc::plant
