#include "tools/process/child_process.h"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

namespace neurodmc::process {

namespace {

int ExitCodeOf(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

// The child's side, between fork and exec: async-signal-safe calls only. A failure is
// reported to the parent through the pipe (its errno) before the child exits.
[[noreturn]] void StartChild(char* const* args, int log_fd, int error_fd, const cpu_set_t* cpus,
                             bool end_with_parent, pid_t parent, const char* working_dir) {
  if (end_with_parent) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the parent is already gone
  }
  if (log_fd >= 0 && (dup2(log_fd, STDOUT_FILENO) < 0 || dup2(log_fd, STDERR_FILENO) < 0)) {
    const int error = errno;
    [[maybe_unused]] const ssize_t n = write(error_fd, &error, sizeof error);
    _exit(127);
  }
  close(STDIN_FILENO);
  if (working_dir != nullptr && chdir(working_dir) != 0) {
    const int error = errno;
    [[maybe_unused]] const ssize_t n = write(error_fd, &error, sizeof error);
    _exit(127);
  }
  if (cpus != nullptr && sched_setaffinity(0, sizeof *cpus, cpus) != 0) {
    const int error = errno;
    [[maybe_unused]] const ssize_t n = write(error_fd, &error, sizeof error);
    _exit(126);
  }
  execv(args[0], args);
  const int error = errno;
  [[maybe_unused]] const ssize_t n = write(error_fd, &error, sizeof error);
  _exit(127);
}

}  // namespace

ChildProcess::ChildProcess(std::vector<std::string> argv, const std::string& log_path)
    : ChildProcess(std::move(argv), ChildOptions{log_path, -1, false, {}}) {}

ChildProcess::ChildProcess(std::vector<std::string> argv, const ChildOptions& options) {
  if (argv.empty()) throw std::invalid_argument("ChildProcess needs a program");
  name_ = std::filesystem::path(argv[0]).filename().string();
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  if (options.cpu >= 0) CPU_SET(options.cpu, &cpus);

  int log_fd = -1;
  if (!options.log_path.empty()) {
    log_fd = open(options.log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0) {
      throw std::runtime_error("cannot start " + argv[0] + ": cannot open " + options.log_path +
                               ": " + std::strerror(errno));
    }
  }
  int error_pipe[2];  // closed on exec: an empty read means the exec succeeded
  if (pipe2(error_pipe, O_CLOEXEC) != 0) {
    const int error = errno;
    if (log_fd >= 0) close(log_fd);
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(error));
  }
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ == 0) {
    StartChild(args.data(), log_fd, error_pipe[1], options.cpu >= 0 ? &cpus : nullptr,
               options.end_with_parent, parent,
               options.working_dir.empty() ? nullptr : options.working_dir.c_str());
  }
  const int fork_error = errno;
  close(error_pipe[1]);
  if (log_fd >= 0) close(log_fd);
  if (pid_ < 0) {
    close(error_pipe[0]);
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(fork_error));
  }
  int child_error = 0;
  ssize_t n = 0;
  do {
    n = read(error_pipe[0], &child_error, sizeof child_error);
  } while (n < 0 && errno == EINTR);
  close(error_pipe[0]);
  if (n > 0) {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(child_error));
  }
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : name_(std::move(other.name_)), pid_(other.pid_), exit_code_(other.exit_code_) {
  other.pid_ = -1;
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !exit_code_) Stop(std::chrono::seconds(2));
}

bool ChildProcess::Finished() {
  if (exit_code_) return true;
  if (pid_ <= 0) return false;
  int status = 0;
  const pid_t done = waitpid(pid_, &status, WNOHANG);
  if (done == pid_) exit_code_ = ExitCodeOf(status);
  return exit_code_.has_value();
}

std::optional<int> ChildProcess::Wait(std::chrono::nanoseconds timeout) {
  // waitpid has no timeout; poll at 10 ms, which bounds the wait and costs nothing here.
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!Finished()) {
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return exit_code_;
}

int ChildProcess::Stop(std::chrono::nanoseconds grace) {
  if (Finished()) return *exit_code_;
  if (pid_ <= 0) return -1;  // moved from: never kill(-1, ...)
  kill(pid_, SIGTERM);
  if (const auto code = Wait(grace)) return *code;
  return Kill();
}

int ChildProcess::Kill() {
  if (Finished()) return *exit_code_;
  if (pid_ <= 0) return -1;
  kill(pid_, SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
  exit_code_ = ExitCodeOf(status);
  return *exit_code_;
}

}  // namespace neurodmc::process
