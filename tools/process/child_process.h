#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace neurodmc::process {

/// How a ChildProcess is started.
struct ChildOptions {
  /// stdout and stderr are appended to this file; empty: they are inherited.
  std::string log_path;
  /// Pin the child (and so every thread it starts) to this CPU; -1: the scheduler decides.
  int cpu = -1;
  /// Should this process die without ending the child (kill -9, a test's timeout), the
  /// kernel sends the child SIGTERM (PR_SET_PDEATHSIG: tied to the thread that starts it).
  bool end_with_parent = false;
  /// The child's working directory; empty: the parent's.
  std::string working_dir;
};

/// A child process that is always ended by PID: Stop() sends SIGTERM, waits a bounded
/// time, then SIGKILLs; the destructor does the same if nobody did.
class ChildProcess {
 public:
  /// Starts argv[0] (a path, not searched in $PATH) with the given arguments; its stdin is
  /// closed. stdout and stderr go to `log_path` (appended) when it is not empty, else they
  /// are inherited.
  /// @throws std::runtime_error when the process cannot be started (e.g. no such program).
  ChildProcess(std::vector<std::string> argv, const std::string& log_path = {});
  /// @throws std::runtime_error when the process cannot be started or pinned.
  ChildProcess(std::vector<std::string> argv, const ChildOptions& options);
  ~ChildProcess();
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  const std::string& name() const { return name_; }
  /// The exit code once it has ended and that was seen (Wait, Finished, Stop, Kill).
  const std::optional<int>& exit_code() const { return exit_code_; }

  /// Waits up to `timeout` for the process to end by itself. Returns its exit code (128 + n
  /// for signal n), or nothing if it is still running.
  std::optional<int> Wait(std::chrono::nanoseconds timeout);
  /// Whether it has ended (without blocking).
  bool Finished();
  /// SIGTERM, then SIGKILL after `grace`. Returns the exit code.
  int Stop(std::chrono::nanoseconds grace = std::chrono::seconds(5));
  /// SIGKILL at once (a crash, for tests). Returns the exit code.
  int Kill();

 private:
  std::string name_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

}  // namespace neurodmc::process
