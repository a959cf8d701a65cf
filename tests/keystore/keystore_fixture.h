#pragma once

// A fresh keystore per test, and the small file edits the refusal tests make.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/test_folder.h"
#include "tools/keystore/enclave_check.h"
#include "tools/keystore/keystore.h"
#include "tools/keystore/text_file.h"

namespace neurodmc::keystore::testing {

namespace fs = std::filesystem;

inline constexpr std::chrono::hours kDay{24};

class KeystoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    folder_ = neurodmc::testing::TestFolder("keystore-" + test);
    keystore_ = folder_ / "keystore";
    CreateKeystore(keystore_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  fs::path Add(const std::string& name, const std::string& role) {
    IdentityOptions options;
    options.name = name;
    options.role = role;
    return AddIdentity(keystore_, options);
  }

  // A second keystore, with a CA of its own.
  fs::path OtherKeystore() {
    const fs::path other = folder_ / "other";
    CreateKeystore(other);
    return other;
  }

  fs::path folder_;
  fs::path keystore_;
};

/// Whether @p problems name @p file with a reason holding @p words.
inline bool HasProblem(const std::vector<EnclaveProblem>& problems, const std::string& file,
                       const std::string& words) {
  return std::any_of(problems.begin(), problems.end(), [&](const EnclaveProblem& problem) {
    return problem.file == file && problem.reason.find(words) != std::string::npos;
  });
}

/// The problems as text, for a failing assertion's message.
inline std::string Describe(const std::vector<EnclaveProblem>& problems) {
  std::string text;
  for (const EnclaveProblem& problem : problems)
    text += problem.file + ": " + problem.reason + "\n";
  return text.empty() ? "no problem" : text;
}

inline void WritePublic(const fs::path& file, const std::string& text) {
  WriteTextFile(file, text, kPublicFileMode);
}

}  // namespace neurodmc::keystore::testing
