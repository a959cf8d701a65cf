#pragma once

#include <string>

#include "common/time_scale.h"
#include "tools/process/cli_app_fwd.h"
#include "tools/process/process_support.h"

namespace neurodmc::plant {

/// What a simulated plant process runs, whatever DDS it speaks: neurodmc-plant (Fast DDS)
/// and neurodmc-cyclone-plant (Cyclone DDS) take the same options.
struct PlantRunOptions {
  process::CommonOptions common;
  bool lockstep = false;
  double time_scale = kDefaultTimeScale;
  int cycles = 0;
  long samples = 0;
  std::string pattern = "training";
  std::string pattern_csv;
  std::string plant_file;
  double timeout = 10.0;
  double discovery_timeout = 15.0;
  int wait_readers = 1;
  /// Then, until no new measurement reader has matched for this long (seconds).
  double settle = 0.5;
};

/// The common options (--domain, --loop-id, --config, --log-level) and the run's.
void AddPlantRunOptions(CLI::App& app, PlantRunOptions* options);

}  // namespace neurodmc::plant
