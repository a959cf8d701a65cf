#pragma once

#include <string>
#include <vector>

#include "common/time_scale.h"
#include "tools/config/scenario.h"

namespace neurodmc::launch {

/// The command line of neurodmc-launch.
struct LaunchOptions {
  std::string scenario;
  int domain = -1;  ///< < 0: one from the PID
  std::string loop_id = "loop1";
  bool lockstep = false;
  double time_scale = kDefaultTimeScale;  ///< real time: simulated seconds per second
  int cycles = 0;                         ///< 0: the scenario's
  std::string pattern = "training";
  std::string kind = "neural";
  std::string weights;  ///< the network's starting weights (empty: the scenario's seed)
  std::string out = "out/launch";
  double timeout = 0.0;  ///< seconds for the whole run (0: from its length)
  /// Passed on to the plant: faults on purpose, and no readback (neurodmc-plant --help).
  double hold_controls = 0.0;
  std::vector<std::string> bad_readings;  ///< --bad-reading CV:FROM:TO, each
  bool no_readback = false;
  /// The plant and the controller run with --realtime (SCHED_FIFO, memory locked).
  bool realtime = false;
  /// DDS Security: a throwaway keystore in out/keystore, one identity per process.
  bool secure = false;
  /// Passed on to the monitor: a DMC-alone run's summary.json, the reference line of its
  /// ISE plot (empty: none).
  std::string dmc_alone_summary;
  /// Passed on to the monitor: serve the operator's web page on [ADDR:]PORT (empty: none).
  /// Under --secure the monitor's identity is then an operator's, so that its page may write.
  std::string http;
};

/// What one launch runs: a domain of its own, the run's length, the command line of each
/// process and the files they leave in `out`.
struct LaunchPlan {
  std::string plant_name;
  std::string loop_id;
  int domain = 0;
  int cycles = 0;
  int cycle_samples = 0;
  long samples = 0;  ///< cycles · cycle_samples: where the monitor stops
  bool lockstep = false;
  double time_scale = 0.0;
  std::string out;         ///< absolute
  std::string weights;     ///< the controller's checkpoint, out/weights.txt
  std::string ready_file;  ///< the monitor writes it once the controller reaches it
  std::string controller_log, plant_log;
  /// --secure: the keystore to make before the processes start, and each one's enclave in
  /// it (empty: unsecured).
  std::string keystore;
  std::string plant_enclave, controller_enclave, monitor_enclave;
  std::string monitor_role = "monitor";  ///< its keystore role: "operator" with --http
  std::vector<std::string> monitor, controller, plant;  ///< argv of each process
  double discovery_seconds = 30.0;  ///< for the monitor and the controller to meet
  double run_seconds = 0.0;         ///< for the plant's run: its wall-clock length plus slack
};

/// The plan for @p options on @p scenario (already loaded, so already checked). The
/// binaries are taken from @p binary_dir; the domain, unless given, follows from @p pid.
/// Touches no file.
LaunchPlan MakeLaunchPlan(const LaunchOptions& options, const config::Scenario& scenario,
                          const std::string& binary_dir, int pid);

/// The line a launch opens with: the plant, the run's length and pace, the domain, the
/// results folder.
std::string Headline(const LaunchPlan& plan);

/// The lines a launch ends with: where the log, the plots, the weights and the process
/// logs are.
std::string ResultsText(const LaunchPlan& plan);

}  // namespace neurodmc::launch
