#include "tools/process/real_time.h"

#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>

namespace neurodmc::process {

void AddRealTimeOptions(CLI::App& app, RealTimeOptions* options) {
  app.add_flag("--realtime", options->enabled,
               "real-time scheduling: SCHED_FIFO for every thread of the process and its memory "
               "locked (a warning, and the run goes on unprivileged, where the system refuses)");
  app.add_option("--realtime-priority", options->priority, "the SCHED_FIFO priority")
      ->check(CLI::Range(1, 99))
      ->capture_default_str();
}

bool EnterRealTime(const RealTimeOptions& options, const std::string& process_name) {
  if (!options.enabled) return false;
  bool ok = true;
  sched_param param{};
  param.sched_priority = options.priority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
    spdlog::warn(
        "{}: --realtime: SCHED_FIFO {} refused ({}): running with normal scheduling; grant "
        "CAP_SYS_NICE (or run as root), and check /proc/sys/kernel/sched_rt_runtime_us",
        process_name, options.priority, std::strerror(errno));
    ok = false;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    spdlog::warn(
        "{}: --realtime: mlockall refused ({}): memory may page; raise the memlock limit "
        "(ulimit -l) or grant CAP_IPC_LOCK",
        process_name, std::strerror(errno));
    ok = false;
  }
  if (ok)
    spdlog::info("{}: real time: SCHED_FIFO {}, memory locked", process_name, options.priority);
  return ok;
}

}  // namespace neurodmc::process
