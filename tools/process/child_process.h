#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace neurodmc::process {

/// A child process that is always ended by PID: Stop() sends SIGTERM, waits a bounded
/// time, then SIGKILLs; the destructor does the same if nobody did.
class ChildProcess {
 public:
  /// Starts argv[0] (a path) with the given arguments. stdout and stderr go to `log_path`
  /// (appended) when it is not empty, else they are inherited.
  /// @throws std::runtime_error when the process cannot be started.
  ChildProcess(std::vector<std::string> argv, const std::string& log_path = {});
  ~ChildProcess();
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  const std::string& name() const { return name_; }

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
