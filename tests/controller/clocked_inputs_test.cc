// Clocked mode: the newest measurement and disturbance, each within its age limit.
#include "controller/clocked_inputs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace neurodmc::controller {
namespace {

TEST(ClockedInputsTest, MissingUntilBothHaveCome) {
  ClockedInputs inputs(2, 1, 0.5, 0.5);
  EXPECT_EQ(inputs.Check(0.0), Rejection::kMissing);
  EXPECT_EQ(inputs.OnMeasurement(7, 21.0, Eigen::Vector2d(1, 2), 10.0), Rejection::kNone);
  EXPECT_EQ(inputs.Check(10.1), Rejection::kMissing);
  EXPECT_EQ(inputs.OnDisturbance(3, Eigen::VectorXd::Constant(1, 0.4), 10.05), Rejection::kNone);
  EXPECT_EQ(inputs.Check(10.1), Rejection::kNone);
  EXPECT_EQ(inputs.measurement()->sequence_number, 7u);
  EXPECT_EQ(inputs.measurement()->sample_time, 21.0);
}

TEST(ClockedInputsTest, EachAgeLimitIsItsOwn) {
  ClockedInputs inputs(2, 1, 0.2, 1.0);
  inputs.OnMeasurement(0, 0.0, Eigen::Vector2d(1, 2), 10.0);
  inputs.OnDisturbance(0, Eigen::VectorXd::Constant(1, 0.4), 10.0);
  EXPECT_EQ(inputs.Check(10.2), Rejection::kNone);    // exactly at the limit: still usable
  EXPECT_EQ(inputs.Check(10.21), Rejection::kStale);  // the measurement is too old
  inputs.OnMeasurement(1, 0.3, Eigen::Vector2d(1, 2), 10.9);
  EXPECT_EQ(inputs.Check(11.0), Rejection::kNone);    // the disturbance may be 1 s old
  EXPECT_EQ(inputs.Check(11.01), Rejection::kStale);  // but not more
}

TEST(ClockedInputsTest, KeepsTheNewestAndRefusesWhatIsBad) {
  ClockedInputs inputs(2, 1, 1.0, 1.0);
  EXPECT_EQ(inputs.OnMeasurement(5, 15.0, Eigen::Vector2d(1, 2), 1.0), Rejection::kNone);
  EXPECT_EQ(inputs.OnMeasurement(4, 12.0, Eigen::Vector2d(9, 9), 1.1), Rejection::kOutOfOrder);
  EXPECT_EQ(inputs.OnMeasurement(6, 18.0, Eigen::Vector3d(1, 2, 3), 1.1), Rejection::kWrongLength);
  EXPECT_EQ(inputs.OnMeasurement(6, 18.0, Eigen::Vector2d(std::nan(""), 2), 1.1),
            Rejection::kNonFinite);
  EXPECT_EQ(inputs.OnDisturbance(0, Eigen::VectorXd::Constant(1, INFINITY), 1.1),
            Rejection::kNonFinite);
  // A tick echoes the sample time (found by tests/fuzz).
  EXPECT_EQ(inputs.OnMeasurement(6, std::nan(""), Eigen::Vector2d(1, 2), 1.1),
            Rejection::kNonFinite);
  EXPECT_EQ(inputs.measurement()->values, Eigen::Vector2d(1, 2));  // the good one is kept
  EXPECT_EQ(inputs.measurement()->arrived_s, 1.0);
  // A re-sent sample refreshes its age.
  EXPECT_EQ(inputs.OnMeasurement(5, 15.0, Eigen::Vector2d(1, 2), 1.5), Rejection::kNone);
  EXPECT_EQ(inputs.measurement()->arrived_s, 1.5);
}

TEST(ClockedInputsTest, ALoopWithoutDisturbancesNeedsOnlyTheMeasurement) {
  ClockedInputs inputs(1, 0, 0.5, 0.5);
  inputs.OnMeasurement(0, 0.0, Eigen::VectorXd::Constant(1, 3.0), 2.0);
  EXPECT_EQ(inputs.Check(2.4), Rejection::kNone);
}

TEST(ClockedInputsTest, RefusesNonPositiveLimits) {
  EXPECT_THROW(ClockedInputs(2, 1, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(ClockedInputs(2, 1, 1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(ClockedInputs(2, 1, std::numeric_limits<double>::quiet_NaN(), 1.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace neurodmc::controller
