// ControlComparison: the verdicts, max |Δu| against values worked out by hand, NaN, and the
// CSV it writes.
#include "tools/replay/control_comparison.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace neurodmc::replay {
namespace {

using Values = std::optional<std::vector<double>>;

TEST(ControlComparisonTest, ExactReproductionMatchesWithZeroTolerance) {
  ControlComparison c(0.0, {"R", "S"});
  EXPECT_EQ(c.Add(0, 0.0, Values{{0.1, 1.0 / 3.0}}, Values{{0.1, 1.0 / 3.0}}),
            ControlVerdict::kMatch);
  // One ulp off is a mismatch at tolerance 0.
  const double third = 1.0 / 3.0;
  const double next = std::nextafter(third, 1.0);
  EXPECT_EQ(c.Add(1, 3.0, Values{{0.1, third}}, Values{{0.1, next}}), ControlVerdict::kMismatch);
  const ComparisonSummary& s = c.summary();
  EXPECT_EQ(s.compared, 2u);
  EXPECT_EQ(s.matched, 1u);
  EXPECT_EQ(s.mismatched, 1u);
  EXPECT_EQ(s.max_abs_diff, next - third);
  EXPECT_EQ(s.max_abs_diff_sequence, 1u);
  EXPECT_FALSE(s.all_match());
}

TEST(ControlComparisonTest, ToleranceMissingAndUnrecorded) {
  ControlComparison c(1e-6);
  EXPECT_EQ(c.Add(0, 0, Values{{1.0, 2.0}}, Values{{1.0 + 5e-7, 2.0 - 1e-7}}),
            ControlVerdict::kMatch);
  EXPECT_EQ(c.Add(1, 3, Values{{1.0, 2.0}}, Values{{1.0, 2.5}}), ControlVerdict::kMismatch);
  EXPECT_EQ(c.Add(2, 6, Values{{1.0, 2.0}}, std::nullopt), ControlVerdict::kMissing);
  EXPECT_EQ(c.Add(3, 9, std::nullopt, Values{{1.0, 2.0}}), ControlVerdict::kUnrecorded);
  EXPECT_EQ(c.Add(4, 12, std::nullopt, std::nullopt), ControlVerdict::kNeither);
  const ComparisonSummary& s = c.summary();
  EXPECT_EQ(s.samples, 5u);
  EXPECT_EQ(s.compared, 2u);
  EXPECT_EQ(s.matched, 1u);
  EXPECT_EQ(s.mismatched, 1u);
  EXPECT_EQ(s.missing, 1u);
  EXPECT_EQ(s.unrecorded, 1u);
  EXPECT_EQ(s.max_abs_diff, 0.5);
  EXPECT_EQ(s.max_abs_diff_sequence, 1u);
}

TEST(ControlComparisonTest, NanAgainstNanIsEqualAndOtherLengthsAreInfinitelyFar) {
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ControlComparison::MaxAbsDiff({nan, 1.0}, {nan, 1.25}), 0.25);
  EXPECT_EQ(ControlComparison::MaxAbsDiff({nan}, {0.0}), inf);
  EXPECT_EQ(ControlComparison::MaxAbsDiff({1.0}, {1.0, 2.0}), inf);
  EXPECT_EQ(ControlComparison::MaxAbsDiff({inf}, {inf}), inf);  // ∞ − ∞ is NaN: not equal
  EXPECT_EQ(ControlComparison::MaxAbsDiff({}, {}), 0.0);
  ControlComparison c(1e300);
  EXPECT_EQ(c.Add(0, 0, Values{{1.0}}, Values{{1.0, 2.0}}), ControlVerdict::kMismatch);
}

TEST(ControlComparisonTest, CsvHasExactNumbersAndEmptyFieldsForAbsentControls) {
  ControlComparison c(0.0, {"R", "S"});
  c.Add(0, 0.0, Values{{0.1, 0.2}}, Values{{0.1, 0.30000000000000004}});
  c.Add(1, 3.0, Values{{0.1, 0.2}}, std::nullopt);
  EXPECT_EQ(c.Csv(),
            "seq,time,u_recorded:R,u_recorded:S,u_replayed:R,u_replayed:S,max_abs_diff,verdict\n"
            "0,0,0.1,0.2,0.1,0.30000000000000004,0.10000000000000003,mismatch\n"
            "1,3,0.1,0.2,,,,missing\n");
  ControlComparison unnamed(0.0, {"only one"});
  unnamed.Add(0, 0.0, Values{{1.0, 2.0}}, Values{{1.0, 2.0}});
  EXPECT_EQ(
      unnamed.Csv().substr(0, unnamed.Csv().find('\n')),
      "seq,time,u_recorded:u1,u_recorded:u2,u_replayed:u1,u_replayed:u2,max_abs_diff,verdict");
}

}  // namespace
}  // namespace neurodmc::replay
