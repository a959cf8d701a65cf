#pragma once

#include <chrono>
#include <functional>
#include <string>

#include "tools/monitor/console_view.h"
#include "tools/monitor/monitor.h"
#include "tools/monitor/stop_rule.h"

namespace neurodmc::monitor {

/// The main thread of a live monitor while the DDS listeners feed the Monitor: every
/// `pace` (the view's refresh, 5 Hz) it writes the ready file once the peers are heard,
/// checks the log for a write error and the StopRule, and renders the view; it returns
/// why it stopped, after the last render. Knows nothing of DDS.
class MonitorLoop {
 public:
  enum class Outcome {
    kStopRule,     ///< the StopRule ended the run
    kStopRequest,  ///< SIGINT or SIGTERM
    kWriteFailed,  ///< the sample log could not write (see SampleLog::error)
  };

  /// What the loop asks the world; each is called from the loop's thread only.
  struct Ports {
    /// Waits up to the given time for a stop request (SIGINT, SIGTERM); true if one came.
    std::function<bool(std::chrono::milliseconds)> stop_wait;
    /// Whether the peers a launcher waits for reach the monitor (the controller's actions
    /// and statuses), so that it starts the plant only when no sample can be lost to
    /// discovery. Not asked once the ready file is written, nor without one.
    std::function<bool()> peers_ready;
    /// The sample log's first write error, "" while every write succeeded (may be empty).
    std::function<std::string()> write_error;
  };

  /// @p ready_file: empty for none. @p hub and @p view must outlive the loop.
  MonitorLoop(const Monitor& hub, ConsoleView& view, StopRule rule, std::string ready_file,
              std::chrono::milliseconds pace = std::chrono::milliseconds(200));

  /// @throws std::runtime_error when the ready file cannot be written.
  Outcome Run(const Ports& ports);

 private:
  const Monitor& hub_;
  ConsoleView& view_;
  StopRule rule_;
  std::string ready_file_;
  std::chrono::milliseconds pace_;
};

}  // namespace neurodmc::monitor
