#pragma once

#include <string>

#include "tools/process/cli_app_fwd.h"

namespace neurodmc::process {

/// `--realtime` and `--realtime-priority` of the control-path processes (plant, controller).
struct RealTimeOptions {
  bool enabled = false;
  int priority = 20;  ///< SCHED_FIFO priority, 1..99 (20: above the kernel's defaults' users)
};
void AddRealTimeOptions(CLI::App& app, RealTimeOptions* options);

/// Call before any thread is made (before the DDS participant): the calling thread becomes
/// SCHED_FIFO at @p options.priority, so every thread it starts afterwards (Fast DDS's
/// receive and event threads, which run the control path) inherits it; and the process's
/// memory is locked (mlockall, current and future), so that no page fault stalls the loop.
/// Where the system refuses (no CAP_SYS_NICE, an RT budget of 0, a memlock limit) it warns
/// once, says what to do, and the process runs on unprivileged. Returns whether both held.
bool EnterRealTime(const RealTimeOptions& options, const std::string& process_name);

}  // namespace neurodmc::process
