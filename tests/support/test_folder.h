#pragma once

// A fresh, empty folder for one test of this test process: gtest's temporary folder,
// neurodmc-<name>-<pid>, emptied if an earlier run of the same PID left it.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace neurodmc::testing {

inline std::string TestFolder(const std::string& name) {
  const std::string folder =
      ::testing::TempDir() + "neurodmc-" + name + "-" + std::to_string(getpid());
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

}  // namespace neurodmc::testing
