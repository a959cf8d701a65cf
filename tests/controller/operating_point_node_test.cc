// The controller node in engineering units: absolute values in and out, deviations inside.
#include <gtest/gtest.h>

#include "controller/app/controller_node.h"
#include "tests/controller/wood_berry_fixture.h"
#include "tools/modeling/plant_step_response.h"

namespace neurodmc::controller {
namespace {

using modeling::SampleStepResponse;

NeuralDmc MakeDmc() {
  Dmc dmc(SampleStepResponse(testing::WoodBerryPaper(), testing::kWoodBerrySampleTime, 200),
          {40, 5, Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(1.0, 1.0)});
  return NeuralDmc(std::move(dmc), std::nullopt);
}

OperatingPoint WoodBerryPoint() {
  return {Eigen::Vector2d(96.25, 0.5), Eigen::Vector2d(1.95, 1.71), Eigen::VectorXd::Constant(1, 2.45),
          false, false};
}

// Runs a few samples through a node and returns the MVs it sends.
std::vector<Eigen::VectorXd> RunFiveSamples(ControllerNode& node, const Eigen::Vector2d& y_offset,
                                            double d_offset, const Eigen::Vector2d& setpoint) {
  node.OnSetPoint(setpoint);
  std::vector<Eigen::VectorXd> sent;
  for (std::uint64_t k = 0; k < 5; ++k) {
    node.OnDisturbance(k, Eigen::VectorXd::Constant(1, d_offset + 0.1 * static_cast<double>(k)));
    const auto out = node.OnMeasurement(k, 3.0 * static_cast<double>(k),
                                        y_offset + Eigen::Vector2d(0.02 * static_cast<double>(k), -0.01));
    EXPECT_TRUE(out && out->stepped);
    sent.push_back(*out->u);
  }
  return sent;
}

TEST(OperatingPointNodeTest, AbsoluteValuesGiveTheDeviationRunShiftedByTheOperatingPoint) {
  ControllerNode deviations(MakeDmc(), false);  // the zero point: the wire carries deviations
  ControllerNode absolute(MakeDmc(), false, WoodBerryPoint());
  const OperatingPoint p = WoodBerryPoint();
  const auto u_dev = RunFiveSamples(deviations, Eigen::Vector2d::Zero(), 0.0, Eigen::Vector2d(0.3, -0.1));
  const auto u_abs = RunFiveSamples(absolute, p.outputs, p.disturbances[0], p.outputs + Eigen::Vector2d(0.3, -0.1));
  ASSERT_EQ(u_dev.size(), u_abs.size());
  for (std::size_t k = 0; k < u_dev.size(); ++k) {
    EXPECT_LT(((u_abs[k] - p.inputs) - u_dev[k]).cwiseAbs().maxCoeff(), 1e-12) << "sample " << k;
  }
  EXPECT_GT(u_dev.back().norm(), 1e-3);  // the comparison is not between zeros
}

TEST(OperatingPointNodeTest, WithoutASetPointItHoldsTheOperatingPointAndSendsItsMvs) {
  ControllerNode node(MakeDmc(), false, WoodBerryPoint());
  EXPECT_EQ(node.u(), WoodBerryPoint().inputs);  // before any step: the operating MVs
  node.OnDisturbance(0, WoodBerryPoint().disturbances);
  const auto out = node.OnMeasurement(0, 0.0, WoodBerryPoint().outputs);
  ASSERT_TRUE(out && out->stepped);
  EXPECT_EQ(*out->setpoint, WoodBerryPoint().outputs);
  EXPECT_LT((*out->u - WoodBerryPoint().inputs).cwiseAbs().maxCoeff(), 1e-15);  // at rest: no move
}

TEST(OperatingPointNodeTest, CaptureTakesTheFirstSampleAsTheOperatingPointBumplessly) {
  OperatingPoint point = WoodBerryPoint();
  point.capture_outputs = true;
  point.capture_disturbances = true;
  ControllerNode node(MakeDmc(), false, point);
  const Eigen::Vector2d where(95.1, 0.93);  // wherever the plant happens to be
  node.OnDisturbance(0, Eigen::VectorXd::Constant(1, 2.61));
  const auto out = node.OnMeasurement(0, 0.0, where);
  ASSERT_TRUE(out && out->stepped);
  EXPECT_EQ(node.operating_point().outputs, where);
  EXPECT_EQ(node.operating_point().disturbances[0], 2.61);
  EXPECT_EQ(*out->setpoint, where);  // it holds the plant where it was
  EXPECT_LT((*out->u - point.inputs).cwiseAbs().maxCoeff(), 1e-15);  // no bump
}

TEST(OperatingPointNodeTest, RefusesAPointOfTheWrongSize) {
  OperatingPoint point = WoodBerryPoint();
  point.inputs = Eigen::Vector3d::Zero();
  EXPECT_THROW(ControllerNode(MakeDmc(), false, point), std::invalid_argument);
}

}  // namespace
}  // namespace neurodmc::controller
