#include "tools/process/process_support.h"

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/config_error.h"
#include "tests/support/sanitizer.h"
#include "tests/support/wait_until.h"

namespace neurodmc::process {
namespace {

using namespace std::chrono_literals;

// The stop request is process-wide and cannot be taken back, so each case runs in a child
// process of its own (a death test); "threadsafe" starts that child afresh, as the signal
// watcher is a thread.
class ShutdownSignalTest : public ::testing::Test {
 protected:
  void SetUp() override { GTEST_FLAG_SET(death_test_style, "threadsafe"); }
};

TEST_F(ShutdownSignalTest, NothingIsRequestedUntilSomethingAsks) {
  EXPECT_EXIT(
      {
        ShutdownSignal::Install();
        const bool woke = ShutdownSignal::WaitFor(20ms);
        std::exit(!woke && !ShutdownSignal::requested() ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST_F(ShutdownSignalTest, RequestWakesAWaiterOnAnotherThread) {
  EXPECT_EXIT(
      {
        bool woke = false;
        std::thread waiter([&] { woke = ShutdownSignal::WaitFor(60s); });
        ShutdownSignal::Request();
        waiter.join();
        std::exit(woke && ShutdownSignal::requested() && ShutdownSignal::WaitFor(0ms) ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST_F(ShutdownSignalTest, SigtermAndSigintBecomeAStopRequestOnceInstalled) {
  for (const int signal : {SIGTERM, SIGINT}) {
    EXPECT_EXIT(
        {
          ShutdownSignal::Install();
          ShutdownSignal::Install();  // a second call changes nothing
          std::raise(signal);
          std::exit(ShutdownSignal::WaitFor(60s) && ShutdownSignal::requested() ? 0 : 1);
        },
        ::testing::ExitedWithCode(0), "")
        << "signal " << signal;
  }
}

// Whether thread @p task (its /proc folder) blocks SIGTERM: the kernel never gives it a
// process's SIGTERM then. A sanitizer's own background thread blocks every signal.
bool BlocksSigterm(const std::filesystem::path& task) {
  std::ifstream status(task / "status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("SigBlk:", 0) == 0) {
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      return (mask >> (SIGTERM - 1)) & 1ULL;
    }
  }
  return false;
}

// The threads of this process other than the calling one that may receive SIGTERM, if each
// is asleep (blocked).
std::vector<pid_t> OtherThreadsIfAsleep() {
  std::vector<pid_t> threads;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    const pid_t tid = std::stoi(task.path().filename().string());
    if (tid == static_cast<pid_t>(syscall(SYS_gettid)) || BlocksSigterm(task.path())) continue;
    std::ifstream stat(task.path() / "stat");
    const std::string text((std::istreambuf_iterator<char>(stat)), {});
    const auto state = text.find(") ");  // the state follows the parenthesised name
    if (state == std::string::npos || text[state + 2] != 'S') return {};
    threads.push_back(tid);
  }
  return threads;
}

// The kernel gives a process's signal to any thread, the signal watcher included: blocked
// in read() on its pipe, it must still turn the signal into a stop request.
TEST_F(ShutdownSignalTest, ASignalLandingOnTheWatcherThreadStillStops) {
#if defined(NEURODMC_THREAD_SANITIZER)
  // ThreadSanitizer runs a signal's handler at the receiving thread's next intercepted call,
  // not inside a blocking read(): the watcher, blocked reading the pipe its own handler
  // writes to, then waits for ever. Without it the handler runs inside read().
  GTEST_SKIP() << "ThreadSanitizer defers signal handlers out of blocking calls";
#endif
  EXPECT_EXIT(
      {
        ShutdownSignal::Install();
        std::vector<pid_t> others;
        if (!neurodmc::testing::WaitUntil(
                [&] { return !(others = OtherThreadsIfAsleep()).empty(); }, 5s)) {
          std::exit(2);
        }
        for (const pid_t tid : others) syscall(SYS_tgkill, getpid(), tid, SIGTERM);
        std::exit(ShutdownSignal::WaitFor(10s) ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST_F(ShutdownSignalTest, WithoutInstallSigtermEndsTheProcess) {
  EXPECT_EXIT(std::raise(SIGTERM), ::testing::KilledBySignal(SIGTERM), "");
}

TEST(ExitCodeTest, HasTheDocumentedValues) {
  EXPECT_EQ(kExitOk, 0);
  EXPECT_EQ(kExitFailure, 1);
  EXPECT_EQ(kExitBadConfig, 2);
  EXPECT_EQ(kExitTimeout, 3);
}

TEST(RunProcessTest, PassesTheBodysCodeOn) {
  EXPECT_EQ(RunProcess("p", [] { return 0; }), 0);
  EXPECT_EQ(RunProcess("p", [] { return static_cast<int>(kExitTimeout); }), 3);
  EXPECT_EQ(RunProcess("p", [] { return 42; }), 42);
}

TEST(RunProcessTest, AConfigErrorIsExitCode2WithOneLineSayingWhere) {
  ::testing::internal::CaptureStderr();
  const int code = RunProcess("neurodmc-x", []() -> int {
    throw config::ConfigError("scenario.yaml", "plant.file", "not found");
  });
  const std::string error = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, kExitBadConfig);
  EXPECT_EQ(error, "neurodmc-x: configuration error: scenario.yaml: key 'plant.file': not found\n");
}

TEST(RunProcessTest, AnyOtherExceptionIsExitCode1WithOneLine) {
  for (const bool logic : {false, true}) {
    ::testing::internal::CaptureStderr();
    const int code = RunProcess("neurodmc-x", [logic]() -> int {
      if (logic) throw std::logic_error("broken invariant");
      throw std::runtime_error("no participant");
    });
    const std::string error = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(code, kExitFailure);
    EXPECT_EQ(error, logic ? "neurodmc-x: fatal: broken invariant\n"
                           : "neurodmc-x: fatal: no participant\n");
  }
}

TEST(SecondsPerTimeUnitTest, KnowsSecondsMinutesAndHours) {
  EXPECT_EQ(SecondsPerTimeUnit(""), 1.0);
  EXPECT_EQ(SecondsPerTimeUnit("s"), 1.0);
  EXPECT_EQ(SecondsPerTimeUnit("min"), 60.0);
  EXPECT_EQ(SecondsPerTimeUnit("h"), 3600.0);
}

TEST(SecondsPerTimeUnitTest, RefusesAnUnknownUnitByName) {
  for (const std::string unit : {"day", "S", "minutes"}) {
    try {
      SecondsPerTimeUnit(unit);
      ADD_FAILURE() << unit << ": no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + unit + "'"), std::string::npos) << e.what();
    }
  }
}

// Parses @p args (without the program name) with the common options.
int Parse(CommonOptions* options, std::vector<std::string> args, bool config_required = true) {
  CLI::App app{"test"};
  AddCommonOptions(app, options, config_required);
  args.insert(args.begin(), "test");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code();
  }
  return 0;
}

TEST(CommonOptionsTest, ParsesEveryCommonOption) {
  const std::string config = ::testing::TempDir() + "process_support_test.yaml";
  std::ofstream(config) << "{}\n";
  CommonOptions options;
  ASSERT_EQ(Parse(&options, {"--domain", "232", "--loop-id", "north", "--config", config,
                             "--log-level", "warn"}),
            0);
  EXPECT_EQ(options.domain, 232);
  EXPECT_EQ(options.loop_id, "north");
  EXPECT_EQ(options.config, config);
  EXPECT_EQ(options.log_level, "warn");
}

TEST(CommonOptionsTest, HasDefaultsAndRefusesBadValues) {
  const std::string config = ::testing::TempDir() + "process_support_test.yaml";
  std::ofstream(config) << "{}\n";
  CommonOptions defaults;
  ASSERT_EQ(Parse(&defaults, {}, /*config_required=*/false), 0);
  EXPECT_EQ(defaults.domain, kDefaultDomain);
  EXPECT_NE(defaults.domain, 0) << "ROS 2 and other DDS applications meet on 0";
  EXPECT_EQ(defaults.loop_id, "loop1");
  EXPECT_EQ(defaults.log_level, "info");

  CommonOptions o;
  EXPECT_NE(Parse(&o, {}), 0);  // --config is required unless told otherwise
  EXPECT_NE(Parse(&o, {"--config", config, "--domain", "233"}), 0);
  EXPECT_NE(Parse(&o, {"--config", config, "--domain", "-1"}), 0);
  EXPECT_NE(Parse(&o, {"--config", config, "--log-level", "loud"}), 0);
  EXPECT_NE(Parse(&o, {"--config", ::testing::TempDir() + "no-such-file.yaml"}), 0);
}

TEST(SetUpLoggingTest, MakesTheNamedLoggerTheDefaultAtTheGivenLevel) {
  SetUpLogging("process_support_test", "warn");
  EXPECT_EQ(spdlog::default_logger()->name(), "process_support_test");
  EXPECT_EQ(spdlog::default_logger()->level(), spdlog::level::warn);
}

TEST(ParseCommandLineTest, HelpIsZeroABadLineIsTwoAndAGoodOneGoesOn) {
  const auto parse = [](std::vector<const char*> argv) {
    CLI::App app{"test"};
    int value = 0;
    app.add_option("--value", value)->check(CLI::PositiveNumber);
    argv.insert(argv.begin(), "test");
    return ParseCommandLine(app, static_cast<int>(argv.size()), argv.data());
  };
  EXPECT_EQ(parse({"--help"}), std::optional<int>(0));
  EXPECT_EQ(parse({"--no-such-option"}), std::optional<int>(kExitBadConfig));
  EXPECT_EQ(parse({"--value", "-3"}), std::optional<int>(kExitBadConfig));
  EXPECT_EQ(parse({"--value", "3"}), std::nullopt);
}

// The truth is a shell: it must read the line back to the very arguments.
TEST(ShellCommandLineTest, AShellReadsItBackToTheSameArguments) {
  const std::vector<std::string> args{
      "neurodmc-monitor", "--db",  "a b.sqlite", "it's", "", "$HOME",
      "back\\slash",      "\"q\"", "plain"};
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  const std::string line = ShellCommandLine(static_cast<int>(argv.size()), argv.data());
  EXPECT_EQ(line.rfind("neurodmc-monitor --db 'a b.sqlite' ", 0), 0u) << line;
  const std::string out = ::testing::TempDir() + "shell_command_line.txt";
  const std::string script = "for a in " + line + "; do printf '%s\\n' \"$a\"; done > " + out;
  ASSERT_EQ(std::system(script.c_str()), 0) << script;
  std::ifstream in(out);
  std::vector<std::string> read_back;
  for (std::string arg; std::getline(in, arg);) read_back.push_back(arg);
  EXPECT_EQ(read_back, args) << line;
}

}  // namespace
}  // namespace neurodmc::process
