#include "tools/bench/rtt_summary.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace neurodmc::bench {
namespace {

TEST(RttSummaryTest, NearestRankPercentiles) {
  const std::vector<double> ten{10, 1, 9, 2, 8, 3, 7, 4, 6, 5};
  EXPECT_EQ(NearestRankPercentile(ten, 0.5), 5.0);  // 5 of 10 at or below
  EXPECT_EQ(NearestRankPercentile(ten, 0.51), 6.0);
  EXPECT_EQ(NearestRankPercentile(ten, 0.9), 9.0);
  EXPECT_EQ(NearestRankPercentile(ten, 0.99), 10.0);
  EXPECT_EQ(NearestRankPercentile(ten, 1.0), 10.0);
  EXPECT_EQ(NearestRankPercentile(ten, 0.0), 1.0);
  EXPECT_EQ(NearestRankPercentile({}, 0.5), 0.0);
}

TEST(RttSummaryTest, SummarisesASeriesRoundedToHundredths) {
  std::vector<double> rtt;
  for (int i = 1; i <= 100; ++i) rtt.push_back(i + 0.004);
  const nlohmann::json s = RoundTripSummary(rtt);
  EXPECT_EQ(s["p50"].get<double>(), 50.0);
  EXPECT_EQ(s["p90"].get<double>(), 90.0);
  EXPECT_EQ(s["p99"].get<double>(), 99.0);
  EXPECT_EQ(s["min"].get<double>(), 1.0);
  EXPECT_EQ(s["max"].get<double>(), 100.0);
  EXPECT_EQ(s["mean"].get<double>(), 50.5);
  EXPECT_THROW(RoundTripSummary({}), std::invalid_argument);
}

}  // namespace
}  // namespace neurodmc::bench
