#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace neurodmc::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;
};

// Runs a shell command to its end and returns its exit code and stdout (with stderr too
// when `merge_stderr`).
inline CommandResult RunCommand(const std::string& command, bool merge_stderr) {
  FILE* pipe = popen((command + (merge_stderr ? " 2>&1" : "")).c_str(), "r");
  CommandResult result;
  char buffer[512];
  while (pipe && std::fgets(buffer, sizeof buffer, pipe)) result.output += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace neurodmc::testing
