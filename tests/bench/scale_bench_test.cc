// Runs the real neurodmc-bench-scale on a few short periods with the bare echo peer serving
// every loop, and checks its JSON. It checks that the benchmark works, not how fast: timings
// are never pass/fail.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/run_command.h"

namespace {

const std::string kScaleBench = std::string(NEURODMC_BINARY_DIR) + "/bin/neurodmc-bench-scale";

TEST(ScaleBenchTest, OneEchoPeerAnswersEveryLoop) {
  // 3 loops, 2 warm-up periods and 6 measured ones of 0.5 s each: an answer has half a
  // second before the next sample, or the end, is due.
  const auto run = neurodmc::testing::RunCommand(
      kScaleBench + " --echo --sizes 3 --period 0.5 --seconds 3 --warmup 2 --idle-seconds 0",
      /*merge_stderr=*/false);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json report = nlohmann::json::parse(run.output, nullptr, false);
  ASSERT_FALSE(report.is_discarded()) << "not JSON:\n" << run.output;
  ASSERT_EQ(report["results"].size(), 1u) << report.dump(2);
  const nlohmann::json& result = report["results"][0];
  EXPECT_EQ(result["peer"], "neurodmc-bench-echo --status");
  EXPECT_EQ(result["loops"], 3);
  // Every loop got the answer to its newest sample, so the one process served all three.
  EXPECT_EQ(result["loops_missing_answers"], 0) << result.dump(2);
  EXPECT_EQ(result["round_trips"], 3 * 6) << result.dump(2);
  EXPECT_GE(result["rtt_p99_us"].get<double>(), result["rtt_p50_us"].get<double>());
}

}  // namespace
