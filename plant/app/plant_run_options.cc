#include "plant/app/plant_run_options.h"

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

namespace neurodmc::plant {

void AddPlantRunOptions(CLI::App& app, PlantRunOptions* options) {
  process::AddCommonOptions(app, &options->common);
  process::AddRealTimeOptions(app, &options->real_time);
  app.add_flag("--lockstep", options->lockstep,
               "advance sample k+1 only once the control answering sample k has come");
  app.add_option("--time-scale", options->time_scale,
                 "real time: simulated seconds per wall-clock second")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--cycles", options->cycles, "cycles of the pattern (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--samples", options->samples, "total samples (overrides --cycles)")
      ->check(CLI::PositiveNumber);
  app.add_option("--pattern", options->pattern, "training, generalization, random, csv or hold")
      ->capture_default_str();
  app.add_option("--pattern-csv", options->pattern_csv,
                 "the pattern file for --pattern csv: a header, then rows `time, d_1..d_nd[, "
                 "r_1..r_ny]` (plant time unit, from 0, rising); each row holds until the next; "
                 "the last row's time is where the pattern ends (rows at 0, T, .., nT run n "
                 "samples)")
      ->check(CLI::ExistingFile);
  app.add_option("--plant", options->plant_file,
                 "simulate this plant file instead of the scenario's (e.g. a mismatched one)")
      ->check(CLI::ExistingFile);
  app.add_option("--timeout", options->timeout, "lockstep: seconds to wait for a control")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--reoffer", options->reoffer,
                 "publish an unanswered sample again after this many seconds (lockstep, and "
                 "sample 0 in real time; shorter on a lossy network)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--discovery-timeout", options->discovery_timeout,
                 "seconds to wait for the controller (and monitor) to appear")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--wait-readers", options->wait_readers,
                 "measurement readers to wait for before starting (controller + monitors)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--settle", options->settle,
                 "then wait until no new reader has matched for this many seconds (so that a "
                 "monitor started before the plant, but discovered after the controller, "
                 "records from sample 0; 0: start at once)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--no-readback", options->no_readback,
               "publish no applied MVs with the measurements (the controller then assumes that "
               "what it sent was applied): for a comparison");
  app.add_option("--hold-controls", options->hold_controls,
                 "a fault on purpose: keep the previous control instead of the new one on this "
                 "share of the samples (0 to 1, seeded by --fault-seed)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--clip-controls", options->clip_controls,
                 "a fault on purpose: clip the applied MVs at these limits, all minima then all "
                 "maxima (absolute, e.g. 1.5 1.5 2.0 2.0 for two MVs)");
  app.add_option("--fault-seed", options->fault_seed, "seed of --hold-controls")
      ->capture_default_str();
}

ControlFaultSpec FaultSpecOf(const PlantRunOptions& options, int num_inputs) {
  ControlFaultSpec spec;
  spec.hold_fraction = options.hold_controls;
  spec.seed = options.fault_seed;
  const auto& clip = options.clip_controls;
  if (!clip.empty()) {
    if (static_cast<int>(clip.size()) != 2 * num_inputs) {
      throw std::invalid_argument("--clip-controls needs " + std::to_string(2 * num_inputs) +
                                  " numbers (a minimum, then a maximum, per MV), not " +
                                  std::to_string(clip.size()));
    }
    spec.clip_min = Eigen::Map<const Eigen::VectorXd>(clip.data(), num_inputs);
    spec.clip_max = Eigen::Map<const Eigen::VectorXd>(clip.data() + num_inputs, num_inputs);
  }
  return spec;
}

}  // namespace neurodmc::plant
