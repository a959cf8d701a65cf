#include "tools/steptest/step_test_control.h"

#include <gtest/gtest.h>

#include "tests/support/wire_samples.h"

namespace neurodmc::steptest {
namespace {

TEST(StepTestControlTest, AnswersTheMeasurementWithAbsoluteMvsAndTheirDeviation) {
  const neurodmc::Measurement m = neurodmc::testing::WireMeasurement("north", 17, 51.0, {1, 2});
  neurodmc::ControlAction control;
  FillControlAction("north", m, Eigen::Vector2d(2.05, 1.5), Eigen::Vector2d(1.95, 1.71), &control);
  EXPECT_EQ(control.loop_id().to_string(), "north");
  EXPECT_EQ(control.sequence_number(), 17u);
  EXPECT_EQ(control.sample_time(), 51.0);
  EXPECT_EQ(control.u(), (std::vector<double>{2.05, 1.5}));
  EXPECT_EQ(control.u_dmc(), (std::vector<double>{2.05 - 1.95, 1.5 - 1.71}));
  EXPECT_EQ(control.u_network(), (std::vector<double>{0.0, 0.0}));
}

TEST(StepTestControlTest, AReusedControlKeepsItsStorage) {
  neurodmc::ControlAction control;
  const Eigen::Vector2d operating(1.0, 1.0);
  FillControlAction("a", neurodmc::testing::WireMeasurement("a", 0, 0.0, {0}),
                    Eigen::Vector2d(1.5, 1.0), operating, &control);
  const double* u = control.u().data();
  const double* u_dmc = control.u_dmc().data();
  FillControlAction("a", neurodmc::testing::WireMeasurement("a", 1, 3.0, {0}),
                    Eigen::Vector2d(1.0, 0.5), operating, &control);
  EXPECT_EQ(control.u().data(), u);
  EXPECT_EQ(control.u_dmc().data(), u_dmc);
  EXPECT_EQ(control.sequence_number(), 1u);
  EXPECT_EQ(control.u_dmc(), (std::vector<double>{0.0, -0.5}));
}

}  // namespace
}  // namespace neurodmc::steptest
