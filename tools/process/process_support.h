#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include "tools/process/cli_app_fwd.h"

namespace neurodmc::process {

/// What every neurodmc process means by its exit code.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,    ///< a run-time failure (a participant, a plant, a file)
  kExitBadConfig = 2,  ///< a bad scenario or command line, found before any DDS entity
  kExitTimeout = 3,    ///< a peer did not answer within its bound (lockstep, discovery)
  kExitRefused = 4,    ///< another controller drives the loop (neurodmc-controller)
};

/// The DDS domain of every process unless --domain says otherwise.
inline constexpr int kDefaultDomain = 7;

/// The options every process takes: --domain, --loop-id, --config, --log-level.
struct CommonOptions {
  /// Not DDS's 0, where ROS 2 and most other DDS applications of the machine meet: a loop
  /// on it would see their topics' traffic and they ours.
  int domain = kDefaultDomain;
  std::string loop_id = "loop1";
  std::string config;
  std::string log_level = "info";
};
void AddCommonOptions(CLI::App& app, CommonOptions* options, bool config_required = true);

/// spdlog on stderr, each line tagged with the process name and its PID.
void SetUpLogging(const std::string& process_name, const std::string& level);

/// SIGINT, SIGTERM and SIGHUP ask the process to stop; the main loop polls or waits on this.
class ShutdownSignal {
 public:
  static void Install();
  static bool requested();
  static void Request();  ///< as if a signal had arrived (for a fatal error in a callback)
  /// Waits up to `timeout` for a stop request; true if one came.
  static bool WaitFor(std::chrono::nanoseconds timeout);
  /// Calls @p callback on a stop request, in the requesting thread (at once if one came
  /// already), so that a process can wake its own main loop. One callback at a time; an
  /// empty one removes it, and once that returns the old one is not running.
  static void OnRequest(std::function<void()> callback);
};

/// Runs a process body: parses nothing itself, but turns every escaping exception into a
/// clear one-line message and an exit code (ConfigError → 2, anything else → 1).
int RunProcess(const std::string& process_name, const std::function<int()>& body);

/// The plant's time unit in seconds ("s", "min", "h"); 1 for an empty unit.
/// @throws std::invalid_argument for an unknown unit.
double SecondsPerTimeUnit(const std::string& unit);

/// Parses the command line into @p app. Returns the exit code when the process should end
/// now: 0 after --help (printed), kExitBadConfig after a bad command line (CLI11's message
/// and a pointer to --help are printed on stderr; CLI11's own codes, 105 and up, would say
/// nothing documented), or nothing when it should go on.
std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv);

/// argv as one line that a POSIX shell reads back to the same arguments: an argument that
/// is empty or holds a space, tab, quote, backslash or $ is single-quoted.
std::string ShellCommandLine(int argc, const char* const* argv);

}  // namespace neurodmc::process
