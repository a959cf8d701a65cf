#include "tools/process/child_process.h"

#include <gtest/gtest.h>
#include <sched.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tests/support/wait_until.h"

namespace neurodmc::process {
namespace {

using namespace std::chrono_literals;

std::string LogPath(const std::string& name) {
  return ::testing::TempDir() + name + "-" + std::to_string(getpid()) + ".log";
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ChildProcessTest, ReportsTheExitCodeOfAChildThatEnds) {
  ChildProcess child({"/bin/sh", "-c", "exit 7"});
  EXPECT_EQ(child.name(), "sh");
  EXPECT_GT(child.pid(), 0);
  EXPECT_EQ(child.Wait(30s), 7);
  EXPECT_TRUE(child.Finished());
  EXPECT_EQ(child.exit_code(), 7);
  EXPECT_EQ(child.Stop(), 7);  // already ended: nothing to stop
}

TEST(ChildProcessTest, AppendsStdoutAndStderrToItsLog) {
  const std::string log = LogPath("child_log");
  std::filesystem::remove(log);
  std::ofstream(log) << "before\n";
  ChildProcess child({"/bin/sh", "-c", "echo out; echo err >&2"}, log);
  ASSERT_EQ(child.Wait(30s), 0);
  EXPECT_EQ(ReadFile(log), "before\nout\nerr\n");
}

TEST(ChildProcessTest, AProgramThatCannotStartThrows) {
  try {
    ChildProcess child({"/nonexistent/neurodmc-nothing"});
    FAIL() << "started pid " << child.pid();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/neurodmc-nothing"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ChildProcess({}), std::invalid_argument);
  EXPECT_THROW(ChildProcess({"/bin/true"}, "/nonexistent/folder/x.log"), std::runtime_error);
}

TEST(ChildProcessTest, StopEndsARunningChildWithSigterm) {
  ChildProcess child({"/usr/bin/tail", "-f", "/dev/null"});
  EXPECT_FALSE(child.Wait(0s).has_value());
  EXPECT_FALSE(child.Finished());
  EXPECT_EQ(child.Stop(30s), 128 + SIGTERM);
}

TEST(ChildProcessTest, AChildThatIgnoresSigtermGetsSigkillAfterTheGrace) {
  // Ignored signals stay ignored across exec: this tail (which never ends by itself) does not end
  // on SIGTERM. It says so once it ignores them.
  const std::string log = LogPath("child_ignores");
  std::filesystem::remove(log);
  ChildProcess child({"/bin/sh", "-c", "trap '' TERM; echo ignoring; exec tail -f /dev/null"}, log);
  ASSERT_TRUE(testing::WaitUntil([&] { return ReadFile(log) == "ignoring\n"; }, 30s));
  EXPECT_EQ(child.Stop(200ms), 128 + SIGKILL);
  EXPECT_TRUE(child.Finished());
}

TEST(ChildProcessTest, KillEndsItAtOnce) {
  ChildProcess child({"/usr/bin/tail", "-f", "/dev/null"});
  EXPECT_EQ(child.Kill(), 128 + SIGKILL);
}

TEST(ChildProcessTest, TheDestructorEndsAChildStillRunning) {
  pid_t pid = -1;
  {
    ChildProcess child({"/usr/bin/tail", "-f", "/dev/null"});
    pid = child.pid();
  }
  // Reaped by the destructor: no process of ours has that PID any more.
  EXPECT_NE(kill(pid, 0), 0);
}

TEST(ChildProcessTest, AMovedFromChildEndsNothing) {
  ChildProcess child({"/usr/bin/tail", "-f", "/dev/null"});
  ChildProcess moved(std::move(child));
  EXPECT_EQ(child.Stop(), -1);  // NOLINT(bugprone-use-after-move): what a moved-from one does
  EXPECT_FALSE(moved.Finished());
  EXPECT_EQ(moved.Stop(30s), 128 + SIGTERM);
}

TEST(ChildProcessTest, PinsTheChildToTheCpuAsked) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  ASSERT_EQ(sched_getaffinity(0, sizeof allowed, &allowed), 0);
  int cpu = -1;
  for (int i = CPU_SETSIZE - 1; i >= 0 && cpu < 0; --i) {
    if (CPU_ISSET(i, &allowed)) cpu = i;
  }
  ASSERT_GE(cpu, 0);
  const std::string log = LogPath("child_pinned");
  std::filesystem::remove(log);
  ChildOptions options;
  options.log_path = log;
  options.cpu = cpu;
  options.end_with_parent = true;
  ChildProcess child({"/bin/sh", "-c", "grep Cpus_allowed_list /proc/self/status"}, options);
  ASSERT_EQ(child.Wait(30s), 0);
  EXPECT_EQ(ReadFile(log), "Cpus_allowed_list:\t" + std::to_string(cpu) + "\n");
}

TEST(ChildProcessTest, StartsInTheWorkingDirectoryAskedOrSaysItCannot) {
  const std::string folder = ::testing::TempDir() + "child_cwd_" + std::to_string(getpid());
  std::filesystem::create_directories(folder);
  const std::string log = LogPath("child_cwd");
  std::filesystem::remove(log);
  ChildOptions options;
  options.log_path = log;
  options.working_dir = folder;
  ChildProcess child({"/bin/sh", "-c", "pwd -P"}, options);
  ASSERT_EQ(child.Wait(30s), 0);
  EXPECT_EQ(ReadFile(log), std::filesystem::canonical(folder).string() + "\n");
  options.working_dir = folder + "/missing";
  try {
    ChildProcess missing({"/bin/true"}, options);
    FAIL() << "started in a folder that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace neurodmc::process
