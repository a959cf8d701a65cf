#include "tools/bench/recorded_rows.h"

#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>

#include "tests/monitor/monitor_test_support.h"
#include "tools/monitor/sample_log.h"

namespace neurodmc::bench {
namespace {

using namespace monitor::testing;

TEST(RecordedRowsTest, CountsEachLoopsSamplesOncePerTable) {
  const std::string path = TestFolder("recorded_rows") + "/log.sqlite";
  {
    monitor::SampleLog log(path, SmallMeta("loop-a"));
    for (std::uint64_t k = 0; k < 5; ++k) {
      log.Append(MakeMeasurement("loop-a", k));
      log.Append(MakeMeasurement("loop-b", k));  // the same sequence numbers, another loop
      log.Append(MakeDisturbance("loop-a", k));
      if (k < 3) log.Append(MakeControlAction("loop-a", k));
    }
    log.Append(MakeMeasurement("loop-a", 4));  // a repeat counts once
    ASSERT_TRUE(log.Flush(std::chrono::seconds(10)));
  }
  const auto counts = DistinctSamplesPerTable(path);
  EXPECT_EQ(counts.at("measurement"), 10u);
  EXPECT_EQ(counts.at("disturbance"), 5u);
  EXPECT_EQ(counts.at("control_action"), 3u);
  EXPECT_EQ(counts.at("controller_status"), 0u);
}

TEST(RecordedRowsTest, AMissingLogIsAnError) {
  EXPECT_THROW(DistinctSamplesPerTable(TestFolder("recorded_rows_missing") + "/none.sqlite"),
               std::runtime_error);
}

}  // namespace
}  // namespace neurodmc::bench
