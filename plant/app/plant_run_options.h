#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/time_scale.h"
#include "plant/app/control_faults.h"
#include "tools/process/cli_app_fwd.h"
#include "tools/process/process_support.h"
#include "tools/process/real_time.h"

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
  /// An unanswered sample is published again this often (seconds).
  double reoffer = 1.0;
  double discovery_timeout = 15.0;
  int wait_readers = 1;
  /// Then, until no new measurement reader has matched for this long (seconds).
  double settle = 0.5;
  /// Publish no applied-MV readback (for a comparison): the controller assumes its own.
  bool no_readback = false;
  /// Faults on purpose (seeded): the share of samples that keep the previous control, and
  /// clip limits (all minima, then all maxima, absolute).
  double hold_controls = 0.0;
  std::vector<double> clip_controls;
  std::uint64_t fault_seed = 1;
  process::RealTimeOptions real_time;
};

/// The faults the options ask for; @p num_inputs: the plant's MVs.
/// @throws std::invalid_argument on a bad share or limits that do not fit.
ControlFaultSpec FaultSpecOf(const PlantRunOptions& options, int num_inputs);

/// The common options (--domain, --loop-id, --config, --log-level) and the run's.
void AddPlantRunOptions(CLI::App& app, PlantRunOptions* options);

}  // namespace neurodmc::plant
