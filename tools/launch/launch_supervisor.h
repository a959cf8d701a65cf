#pragma once

#include <chrono>
#include <functional>
#include <ostream>

#include "tools/launch/launch_plan.h"

namespace neurodmc::launch {

/// Runs a LaunchPlan: the monitor first (so it records from sample 0), then the controller,
/// and the plant only once the monitor hears the controller (no sample is lost to
/// discovery); then waits for the plant, lets the monitor export, and ends every process by
/// PID on every path.
class LaunchSupervisor {
 public:
  /// Waits up to the given time for a stop request (Ctrl-C); true if one came. It also
  /// paces the supervisor's polling.
  using StopWait = std::function<bool(std::chrono::milliseconds)>;

  /// @p out gets the progress and the results, @p err what went wrong.
  LaunchSupervisor(LaunchPlan plan, StopWait stop_wait, std::ostream& out, std::ostream& err);

  /// Returns the launch's exit code: 0; the plant's code when it failed; 1 when another
  /// process ended early or the monitor failed; 3 when the monitor and the controller did
  /// not meet, or the run outlived its bound; 130 when stopped.
  /// @throws std::runtime_error when a process cannot be started or a file made.
  int Run();

 private:
  LaunchPlan plan_;
  StopWait stop_wait_;
  std::ostream& out_;
  std::ostream& err_;
};

}  // namespace neurodmc::launch
