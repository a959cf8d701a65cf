#include "tools/process/process_support.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <csignal>
#include <iostream>
#include <mutex>
#include <thread>

#include "common/config_error.h"

namespace neurodmc::process {

void AddCommonOptions(CLI::App& app, CommonOptions* options, bool config_required) {
  app.add_option("--domain", options->domain, "DDS domain id (0-232)")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--loop-id", options->loop_id, "the loop (keyed instance) this process serves")
      ->capture_default_str();
  auto* config =
      app.add_option("--config", options->config, "scenario YAML file")->check(CLI::ExistingFile);
  if (config_required) config->required();
  app.add_option("--log-level", options->log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
}

void SetUpLogging(const std::string& process_name, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(process_name);
  logger->set_pattern("[%H:%M:%S.%e] [%n " + std::to_string(getpid()) + "] [%^%l%$] %v");
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

namespace {

std::atomic<bool> stop_requested{false};
int wake_pipe[2] = {-1, -1};

// The stop's state, made once and never destroyed: the watcher thread is detached and may
// be in Request() while the process runs its static destructors (a signal during exit), so
// globals with destructors were destroyed under it (found by ThreadSanitizer, a death test
// of ShutdownSignalTest).
struct StopState {
  std::mutex mutex;
  std::condition_variable changed;
  std::function<void()> on_request;  // guarded by mutex
};
StopState& State() {
  static StopState* const kState = new StopState;  // NOLINT(cppcoreguidelines-owning-memory)
  return *kState;
}

// A signal handler may only do async-signal-safe work: it writes one byte to a pipe, and
// a watcher thread turns that into the flag and the notification.
void OnSignal(int) {
  const int saved_errno = errno;  // the interrupted thread may be about to read it
  const char byte = 1;
  [[maybe_unused]] const ssize_t written = write(wake_pipe[1], &byte, 1);
  errno = saved_errno;
}

// The watcher's loop. The signal can land on this very thread, blocked in read(): without
// SA_RESTART that read failed with EINTR, the watcher ended, and the byte its handler had
// just written was never read, so the process ignored SIGTERM for good (seen under load).
void WatchForSignals() {
  char byte = 0;
  for (;;) {
    const ssize_t got = read(wake_pipe[0], &byte, 1);
    if (got == 1) {
      ShutdownSignal::Request();
    } else if (got < 0 && errno == EINTR) {
      continue;
    } else {
      return;  // the pipe is gone: the process is ending
    }
  }
}

}  // namespace

void ShutdownSignal::Install() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (pipe(wake_pipe) != 0) throw std::runtime_error("cannot create the signal pipe");
    std::thread(WatchForSignals).detach();
    struct sigaction action {};
    action.sa_handler = OnSignal;
    action.sa_flags = SA_RESTART;  // no EINTR in the middleware's or SQLite's blocking calls
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    sigaction(SIGHUP, &action, nullptr);  // the terminal closed: stop as cleanly as on Ctrl-C
  });
}

bool ShutdownSignal::requested() { return stop_requested.load(); }

void ShutdownSignal::Request() {
  StopState& state = State();
  {
    std::lock_guard<std::mutex> lock(state.mutex);
    stop_requested = true;
    if (state.on_request) state.on_request();  // under the lock: never after OnRequest({})
  }
  state.changed.notify_all();
}

void ShutdownSignal::OnRequest(std::function<void()> callback) {
  StopState& state = State();
  std::lock_guard<std::mutex> lock(state.mutex);
  state.on_request = std::move(callback);
  if (state.on_request && stop_requested) state.on_request();
}

bool ShutdownSignal::WaitFor(std::chrono::nanoseconds timeout) {
  StopState& state = State();
  std::unique_lock<std::mutex> lock(state.mutex);
  return state.changed.wait_for(lock, timeout, [] { return stop_requested.load(); });
}

int RunProcess(const std::string& process_name, const std::function<int()>& body) {
  try {
    return body();
  } catch (const config::ConfigError& e) {
    std::cerr << process_name << ": configuration error: " << e.what() << "\n";
    return kExitBadConfig;
  } catch (const std::exception& e) {
    std::cerr << process_name << ": fatal: " << e.what() << "\n";
    return kExitFailure;
  }
}

double SecondsPerTimeUnit(const std::string& unit) {
  if (unit.empty() || unit == "s") return 1.0;
  if (unit == "min") return 60.0;
  if (unit == "h") return 3600.0;
  throw std::invalid_argument("unknown time unit '" + unit + "' (expected s, min or h)");
}

std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    (void)app.exit(e);  // prints the message
    return static_cast<int>(kExitBadConfig);
  }
  return std::nullopt;
}

std::string ShellCommandLine(int argc, const char* const* argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.empty() || arg.find_first_of(" \t'\"\\$") != std::string::npos) {
      std::string quoted = "'";
      for (const char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
      arg = quoted + "'";
    }
    line += (i ? " " : "") + arg;
  }
  return line;
}

}  // namespace neurodmc::process
