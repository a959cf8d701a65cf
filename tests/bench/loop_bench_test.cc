// Runs the real neurodmc-bench-loop (which starts the real controller and the echo peer)
// on a few samples and checks its JSON. It checks that the benchmark works, not how fast:
// timings are never pass/fail.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/run_command.h"

namespace {

const std::string kBinary = std::string(NEURODMC_BINARY_DIR) + "/bin/neurodmc-bench-loop";

// stdout only: the JSON (progress goes to stderr, left to ctest's log).
neurodmc::testing::CommandResult RunCommand(const std::string& arguments) {
  return neurodmc::testing::RunCommand(kBinary + " " + arguments, /*merge_stderr=*/false);
}

TEST(LoopBenchTest, PrintsBothRoundTripsAsJson) {
  const auto run = RunCommand("--samples 500");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json result = nlohmann::json::parse(run.output, nullptr, false);
  ASSERT_FALSE(result.is_discarded()) << "not JSON:\n" << run.output;
  for (const char* series : {"loop_rtt_us", "raw_rtt_us"}) {
    ASSERT_TRUE(result.contains(series)) << series;
    const nlohmann::json& s = result[series];
    ASSERT_TRUE(s.contains("p50") && s.contains("p99")) << s.dump();
    EXPECT_GT(s["p50"].get<double>(), 0.0) << series;
    EXPECT_GE(s["p99"].get<double>(), s["p50"].get<double>()) << series;
  }
  ASSERT_TRUE(result.contains("ratio_p50"));
  EXPECT_GT(result["ratio_p50"].get<double>(), 0.0);
  EXPECT_EQ(result["samples"].get<long>(), 500);
}

TEST(LoopBenchTest, MissingControllerFailsCleanly) {
  const auto run = RunCommand(
      "--samples 10 --controller /nonexistent/neurodmc-controller "
      "2>/dev/null");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_TRUE(run.output.empty()) << run.output;
}

}  // namespace
