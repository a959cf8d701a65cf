#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace neurodmc::bench {

/// What neurodmc-bench-scale is asked to measure (its command line).
struct ScaleBenchOptions {
  std::vector<int> sizes{1, 8, 64};
  double period = 1.0;         ///< wall-clock seconds between samples of every loop
  double seconds = 20.0;       ///< measured per size
  int warmup = 3;              ///< periods before measuring
  double idle_seconds = 10.0;  ///< the controller's idle CPU is measured over this, before samples
  int processes = 1;           ///< controller processes the loops are dealt to (one domain)
  std::string scenario;        ///< the loops' scenario
  /// Not empty: a neurodmc-monitor --all-loops records every loop to
  /// <monitor_folder>/loops-<N>.sqlite, and the report says what reached the log.
  std::string monitor_folder;
  /// The loops are answered by neurodmc-bench-echo --status instead of neurodmc-controller:
  /// the same DDS path (two reads, two writes a sample) with nothing computed, the floor
  /// under the controller's cost.
  bool echo = false;
};

/// One controller process hosting N loops, against N simulated plants in this process that
/// all publish on one clock (real time, every period, in a burst): the controller's CPU
/// (user + system, as a share of one core and per loop-sample) and the round trip from just
/// before Measurement(k) of loop i is written to the arrival of the ControlAction answering
/// it. A loop late in the burst waits for those before it: that wait is part of the cost of
/// hosting many loops, and the percentiles show it. With a monitor, the samples its log holds
/// after the run are counted per table against those published, and its CPU is measured
/// over the same window as the controllers'.
class ScaleBench {
 public:
  explicit ScaleBench(ScaleBenchOptions options) : options_(std::move(options)) {}

  /// One size on @p domain: starts the controller (ended by PID), runs, and reports.
  /// @throws std::runtime_error when the controller does not appear or a plant fails.
  nlohmann::json RunSize(int size, int domain) const;

 private:
  ScaleBenchOptions options_;
};

}  // namespace neurodmc::bench
