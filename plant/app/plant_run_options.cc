#include "plant/app/plant_run_options.h"

#include <CLI/CLI.hpp>

namespace neurodmc::plant {

void AddPlantRunOptions(CLI::App& app, PlantRunOptions* options) {
  process::AddCommonOptions(app, &options->common);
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
}

}  // namespace neurodmc::plant
