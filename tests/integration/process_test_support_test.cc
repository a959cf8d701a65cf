// The test support that other multi-process tests lean on.
#include "tests/integration/process_test_support.h"

#include <gtest/gtest.h>

namespace neurodmc::testing {
namespace {

TEST(ProcessTestSupportTest, DescribesTheThreadsOfAProcessThatDoesNotEnd) {
  process::ChildProcess sleeper({"/bin/sleep", "30"});
  ASSERT_TRUE(WaitUntil(
      [&] { return ReadFile("/proc/" + std::to_string(sleeper.pid()) + "/comm") == "sleep\n"; },
      std::chrono::seconds(5)));
  const std::string report = DescribeStuckProcess(sleeper.pid());
  EXPECT_NE(report.find("threads of PID " + std::to_string(sleeper.pid())), std::string::npos)
      << report;
  EXPECT_NE(report.find(" sleep waits in "), std::string::npos) << report;
  sleeper.Stop();
}

TEST(ProcessTestSupportTest, RelativeDifferencesOfNumberLists) {
  EXPECT_EQ(MaxRelativeDifference({1.0, 2.0}, {1.0, 2.0}), 0.0);
  EXPECT_NEAR(MaxRelativeDifference({1.0, 2.0}, {1.0, 2.2}), 0.2 / 2.2, 1e-15);
  EXPECT_EQ(MaxRelativeDifference({1.0}, {1.0, 2.0}), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace neurodmc::testing
