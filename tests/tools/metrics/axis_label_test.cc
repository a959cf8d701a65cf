#include "tools/metrics/axis_label.h"

#include <gtest/gtest.h>

namespace neurodmc::metrics {
namespace {

TEST(AxisLabelTest, NameWithItsUnitOrAlone) {
  EXPECT_EQ(WithUnit("x_D", "mol%"), "x_D [mol%]");
  EXPECT_EQ(WithUnit("x_D", ""), "x_D");
}

TEST(AxisLabelTest, AMissingUnitIsNone) {
  const std::vector<std::string> units{"lb/min", "mol%"};
  EXPECT_EQ(UnitOf(units, 1), "mol%");
  EXPECT_EQ(UnitOf(units, 2), "");
  EXPECT_EQ(UnitOf({}, 0), "");
}

TEST(AxisLabelTest, TheIseIsTheCvUnitSquaredTimesTheTimeUnit) {
  EXPECT_EQ(IseUnit("mol%", "min"), "(mol%)^2 min");
  EXPECT_EQ(IseUnit("mol%", ""), "(mol%)^2");
  EXPECT_EQ(IseUnit("", "min"), "");
}

}  // namespace
}  // namespace neurodmc::metrics
