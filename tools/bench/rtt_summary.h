#pragma once

#include <nlohmann/json.hpp>
#include <vector>

namespace neurodmc::bench {

/// The nearest-rank percentile: the smallest value with at least a share @p p (0..1] of
/// the values at or below it; p = 0 gives the smallest. 0 for no values.
double NearestRankPercentile(std::vector<double> values, double p);

/// A series of round trips (µs): p50, p90, p99, mean, min and max, each rounded to 0.01.
/// @throws std::invalid_argument for an empty series.
nlohmann::json RoundTripSummary(std::vector<double> rtt_us);

}  // namespace neurodmc::bench
