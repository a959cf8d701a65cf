#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace neurodmc::bench {

/// What neurodmc-bench-loop is asked to measure (its command line).
struct LoopBenchOptions {
  long samples = 20000;
  long warmup = 1000;
  long block = 500;
  std::string config;  ///< the scenario the controller and the plant run
  int domain = -1;     ///< the controller's; the echo's is the next one (-1: from the PID)
  std::string transport = "default";  ///< or "udp"
  bool echo_status = false;
  bool status_reader = false;
  bool pin = true;
  double timeout = 10.0;
  double discovery_timeout = 20.0;
  std::string controller;  ///< the binary (empty: next to this one)
  std::vector<std::string> controller_args;
  std::string echo;  ///< the binary (empty: next to this one)
  std::string child_log_level = "warn";
  /// Also a secured loop (DDS Security, a throwaway keystore): a second controller on a
  /// domain of its own, with identities for it and for this end, driven in the same blocks.
  bool secure = false;
  std::string protection = "full";  ///< the secured loop's governance: full or payload
};

/// The closed-loop round trip over DDS against a bare DDS ping-pong. This process is the
/// plant of both: a PlantRunner in lockstep against neurodmc-controller (the scenario's
/// plant, under its training pattern), and one against neurodmc-bench-echo (the loop's
/// latest messages, answered from inside the echo's listener). Both peers run at once, each
/// on a domain of its own, started (and ended, by PID) here; the two series are driven
/// alternately in blocks after a warm-up of each, so that drifts in the load of a noisy
/// machine fall on both alike.
class LoopBench {
 public:
  explicit LoopBench(LoopBenchOptions options);

  /// Runs the benchmark. Returns the process exit code; on success, @p out holds the JSON
  /// report (round trips, their ratios, the peers' CPU per sample, ...).
  /// @throws config::ConfigError for a bad scenario; std::runtime_error when a peer cannot
  ///         be started.
  int Run(nlohmann::json* out);

 private:
  LoopBenchOptions options_;
};

}  // namespace neurodmc::bench
