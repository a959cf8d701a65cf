#pragma once

// A throwaway keystore for one test, made as a user makes one: by neurodmc-keystore init
// and add, run as processes.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {

// Runs neurodmc-keystore with @p args; returns its exit code (-1: it did not end in 60 s)
// and appends its output to @p log.
inline int RunKeystore(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv{Binary("neurodmc-keystore")};
  argv.insert(argv.end(), args.begin(), args.end());
  process::ChildProcess keystore(argv, log);
  const std::optional<int> code = keystore.Wait(std::chrono::seconds(60));
  return code ? *code : (keystore.Stop(), -1);
}

// KEYSTORE = @p folder/keystore with one identity per (name, role), made by `init` with
// @p init_flags; returns KEYSTORE.
inline std::string MakeTestKeystore(const std::string& folder,
                                    const std::vector<std::pair<std::string, std::string>>& ids,
                                    const std::vector<std::string>& init_flags = {}) {
  std::filesystem::create_directories(folder);
  const std::string keystore = folder + "/keystore";
  const std::string log = folder + "/keystore.log";
  std::vector<std::string> init = {"init", keystore};
  init.insert(init.end(), init_flags.begin(), init_flags.end());
  EXPECT_EQ(RunKeystore(init, log), 0) << ReadFile(log);
  for (const auto& [name, role] : ids) {
    EXPECT_EQ(RunKeystore({"add", keystore, name, "--role", role}, log), 0) << ReadFile(log);
  }
  return keystore;
}

}  // namespace neurodmc::testing
