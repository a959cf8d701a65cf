#pragma once

// Finding a program the tests run but do not build (ip, fast-discovery-server).

#include <unistd.h>

#include <cstdlib>
#include <sstream>
#include <string>

namespace neurodmc::testing {

// The first executable named @p program in a folder of $PATH; empty if there is none.
// ChildProcess needs a path (it does not search $PATH itself).
inline std::string FindOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream folders(path != nullptr ? path : "");
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    if (folder.empty()) continue;
    const std::string candidate = folder + "/" + program;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

}  // namespace neurodmc::testing
