#include "tools/bench/rtt_summary.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace neurodmc::bench {

namespace {

double Round2(double v) { return std::round(v * 100.0) / 100.0; }

double PercentileOfSorted(const std::vector<double>& sorted, double p) {
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

}  // namespace

double NearestRankPercentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return PercentileOfSorted(values, p);
}

nlohmann::json RoundTripSummary(std::vector<double> rtt_us) {
  if (rtt_us.empty()) throw std::invalid_argument("no round trips to summarise");
  std::sort(rtt_us.begin(), rtt_us.end());
  double sum = 0.0;
  for (double v : rtt_us) sum += v;
  return {{"p50", Round2(PercentileOfSorted(rtt_us, 0.50))},
          {"p90", Round2(PercentileOfSorted(rtt_us, 0.90))},
          {"p99", Round2(PercentileOfSorted(rtt_us, 0.99))},
          {"mean", Round2(sum / static_cast<double>(rtt_us.size()))},
          {"min", Round2(rtt_us.front())},
          {"max", Round2(rtt_us.back())}};
}

}  // namespace neurodmc::bench
