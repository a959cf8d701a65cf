#pragma once

#include <sys/types.h>

namespace neurodmc::bench {

/// What a process has used so far, summed over its threads (from /proc/PID/task/*):
/// time on a CPU and context switches. Zeros when /proc cannot be read.
struct ProcessUsage {
  double cpu_us = 0.0;
  double context_switches = 0.0;
};
ProcessUsage ReadProcessUsage(pid_t pid);

/// User + system CPU seconds of a process so far (from /proc/PID/stat); 0 when /proc
/// cannot be read.
double CpuSeconds(pid_t pid);

/// The resident set of a process in MiB (VmRSS of /proc/PID/status); 0 when unreadable.
double ResidentMiB(pid_t pid);

}  // namespace neurodmc::bench
