// neurodmc-keystore's commands: what they print and the exit codes (0 ok, 1 problems,
// 2 a bad command line or a refusal).

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/support/run_command.h"
#include "tests/support/test_folder.h"
#include "tools/keystore/enclave_layout.h"

namespace neurodmc::keystore {
namespace {

namespace fs = std::filesystem;
using neurodmc::testing::CommandResult;

class KeystoreCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    folder_ = neurodmc::testing::TestFolder("keystore-cli-" + test);
    keystore_ = (fs::path(folder_) / "keystore").string();
  }
  void TearDown() override { fs::remove_all(folder_); }

  static CommandResult Run(const std::string& arguments) {
    return neurodmc::testing::RunCommand(
        std::string(NEURODMC_BINARY_DIR) + "/bin/neurodmc-keystore " + arguments, true);
  }

  std::string folder_;
  std::string keystore_;
};

bool Contains(const CommandResult& result, const std::string& text) {
  return result.output.find(text) != std::string::npos;
}

TEST_F(KeystoreCliTest, InitAddAndCheckSucceed) {
  const CommandResult init = Run("init " + keystore_);
  ASSERT_EQ(init.exit_code, 0) << init.output;
  const CommandResult add = Run("add " + keystore_ + " controller1 --role controller --days 30");
  ASSERT_EQ(add.exit_code, 0) << add.output;
  EXPECT_FALSE(Contains(init, "PRIVATE KEY") || Contains(add, "PRIVATE KEY"));

  const CommandResult check = Run("check " + keystore_ + " controller1");
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_TRUE(Contains(check, "OK ")) << check.output;
  EXPECT_TRUE(Contains(check, "CN=controller1,OU=controller,O=neurodmc")) << check.output;
  EXPECT_TRUE(Contains(check, "role controller")) << check.output;
  EXPECT_TRUE(Contains(check, "expires 20")) << check.output;

  const CommandResult direct = Run("check " + keystore_ + "/controller1");
  EXPECT_EQ(direct.exit_code, 0) << direct.output;
  const CommandResult all = Run("check " + keystore_);
  EXPECT_EQ(all.exit_code, 0) << all.output;
  EXPECT_TRUE(Contains(all, "role controller")) << all.output;
}

TEST_F(KeystoreCliTest, ASecondInitIsRefused) {
  ASSERT_EQ(Run("init " + keystore_).exit_code, 0);
  const CommandResult again = Run("init " + keystore_);
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_TRUE(Contains(again, "already has a CA")) << again.output;
}

TEST_F(KeystoreCliTest, ALoopIsRefusedWithTheReason) {
  ASSERT_EQ(Run("init " + keystore_).exit_code, 0);
  const CommandResult loop = Run("add " + keystore_ + " plant1 --role plant --loop loop1");
  EXPECT_EQ(loop.exit_code, 2) << loop.output;
  EXPECT_TRUE(Contains(loop, "keyed by loop_id")) << loop.output;
  EXPECT_TRUE(Contains(loop, "partition")) << loop.output;
  EXPECT_FALSE(fs::exists(fs::path(keystore_) / "plant1"));
}

TEST_F(KeystoreCliTest, AnExistingNameIsRefusedUnlessForced) {
  ASSERT_EQ(Run("init " + keystore_).exit_code, 0);
  ASSERT_EQ(Run("add " + keystore_ + " plant1 --role plant").exit_code, 0);
  const CommandResult again = Run("add " + keystore_ + " plant1 --role plant");
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_TRUE(Contains(again, "exists")) << again.output;
  const CommandResult forced = Run("add " + keystore_ + " plant1 --role replay --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_TRUE(Contains(Run("check " + keystore_ + " plant1"), "role replay"));
}

TEST_F(KeystoreCliTest, BadNamesAndRolesAreRefused) {
  ASSERT_EQ(Run("init " + keystore_).exit_code, 0);
  EXPECT_EQ(Run("add " + keystore_ + " 'a/b' --role plant").exit_code, 2);
  const CommandResult role = Run("add " + keystore_ + " plant1 --role boss");
  EXPECT_EQ(role.exit_code, 2) << role.output;
  EXPECT_TRUE(Contains(role, "plant|controller|monitor|operator|steptest|replay|relay"))
      << role.output;
  EXPECT_EQ(Run("add " + keystore_ + " plant1").exit_code, 2);
  EXPECT_EQ(Run("frobnicate").exit_code, 2);
}

TEST_F(KeystoreCliTest, ProblemsArePrintedByFileWithExitCode1) {
  ASSERT_EQ(Run("init " + keystore_).exit_code, 0);
  ASSERT_EQ(Run("add " + keystore_ + " plant1 --role plant").exit_code, 0);
  fs::remove(fs::path(keystore_) / "plant1" / kGovernanceFile);
  const CommandResult check = Run("check " + keystore_ + " plant1");
  EXPECT_EQ(check.exit_code, 1) << check.output;
  EXPECT_TRUE(Contains(check, "governance.p7s: missing\n")) << check.output;
  EXPECT_FALSE(Contains(check, "OK ")) << check.output;
}

TEST_F(KeystoreCliTest, HelpListsTheRoles) {
  const CommandResult help = Run("--help");
  EXPECT_EQ(help.exit_code, 0) << help.output;
  EXPECT_TRUE(Contains(help, "steptest")) << help.output;
  EXPECT_TRUE(Contains(help, "neurodmc/operator_command")) << help.output;
}

}  // namespace
}  // namespace neurodmc::keystore
