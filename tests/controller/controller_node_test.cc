#include "controller/app/controller_node.h"

#include <cmath>

#include <gtest/gtest.h>

#include "controller/app/control_adapter.h"
#include "tests/controller/wood_berry_fixture.h"
#include "tools/modeling/plant_step_response.h"

namespace neurodmc::controller {
namespace {

using modeling::SampleStepResponse;

ControllerNode MakeNode() {
  Dmc dmc(SampleStepResponse(testing::WoodBerryPaper(), testing::kWoodBerrySampleTime, 200),
          {40, 5, Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(1.0, 1.0)});
  return ControllerNode(NeuralDmc(std::move(dmc), std::nullopt), true);
}

const Eigen::VectorXd kD = Eigen::VectorXd::Constant(1, 0.3);

TEST(ControllerNodeTest, PairsMeasurementAndDisturbanceInEitherOrder) {
  ControllerNode node = MakeNode();
  EXPECT_FALSE(node.OnDisturbance(0, kD).has_value());
  const auto first = node.OnMeasurement(0, 0.0, Eigen::Vector2d(0.1, 0.2));
  ASSERT_TRUE(first && first->stepped);
  EXPECT_FALSE(node.OnMeasurement(1, 3.0, Eigen::Vector2d(0.1, 0.2)).has_value());  // waits
  const auto second = node.OnDisturbance(1, kD);
  ASSERT_TRUE(second && second->stepped);
  EXPECT_EQ(second->sequence_number, 1u);
  EXPECT_EQ(node.counters().samples, 2u);
}

TEST(ControllerNodeTest, RejectsBadSamplesAndHoldsTheMvs) {
  ControllerNode node = MakeNode();
  node.OnDisturbance(0, kD);
  ASSERT_TRUE(node.OnMeasurement(0, 0.0, Eigen::Vector2d(0.5, 0.2))->stepped);
  const Eigen::VectorXd held = node.last_action().u;
  const auto wrong = node.OnMeasurement(1, 3.0, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(wrong->rejection, Rejection::kWrongLength);
  EXPECT_TRUE(wrong->publish_control);
  EXPECT_EQ(wrong->action->u, held);
  EXPECT_EQ(node.OnMeasurement(2, 6.0, Eigen::Vector2d(NAN, 0))->rejection, Rejection::kNonFinite);
  const auto duplicate = node.OnMeasurement(0, 0.0, Eigen::Vector2d(0, 0));
  EXPECT_EQ(duplicate->rejection, Rejection::kDuplicate);
  EXPECT_FALSE(duplicate->stepped);
  EXPECT_TRUE(duplicate->publish_control);  // the same answer again, for a plant that lost it
  node.OnDisturbance(5, kD);
  ASSERT_TRUE(node.OnMeasurement(5, 15.0, Eigen::Vector2d(0, 0))->stepped);
  EXPECT_EQ(node.OnMeasurement(4, 12.0, Eigen::Vector2d(0, 0))->rejection, Rejection::kOutOfOrder);
  EXPECT_FALSE(node.OnDisturbance(6, Eigen::Vector2d(1, 1)).has_value());  // bad disturbance first
  EXPECT_EQ(node.OnMeasurement(6, 18.0, Eigen::Vector2d(0, 0))->rejection, Rejection::kWrongLength);
  EXPECT_EQ(node.counters().rejected, 5u);
  EXPECT_EQ(node.counters().samples, 2u);
}

TEST(ControllerNodeTest, NewerMeasurementSupersedesOneStillWaiting) {
  ControllerNode node = MakeNode();
  EXPECT_FALSE(node.OnMeasurement(0, 0.0, Eigen::Vector2d(0, 0)).has_value());
  const auto superseded = node.OnMeasurement(1, 3.0, Eigen::Vector2d(0, 0));
  ASSERT_TRUE(superseded.has_value());
  EXPECT_EQ(superseded->rejection, Rejection::kSuperseded);
  EXPECT_EQ(superseded->sequence_number, 0u);
  EXPECT_TRUE(node.OnDisturbance(1, kD)->stepped);
}

TEST(ControllerNodeTest, ReofferedSampleReplacesTheWaitingOne) {
  ControllerNode node = MakeNode();
  EXPECT_FALSE(node.OnMeasurement(0, 0.0, Eigen::Vector2d(0, 0)).has_value());
  EXPECT_FALSE(node.OnMeasurement(0, 0.0, Eigen::Vector2d(0, 0)).has_value());  // again
  EXPECT_TRUE(node.OnDisturbance(0, kD)->stepped);
  EXPECT_EQ(node.counters().rejected, 0u);
}

TEST(ControllerNodeTest, ManualHoldsAndSetPointIsChecked) {
  ControllerNode node = MakeNode();
  EXPECT_FALSE(node.OnSetPoint(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(node.OnSetPoint(Eigen::Vector2d(1.0, 0.0)));
  node.set_auto(false);
  node.OnDisturbance(0, kD);
  const auto held = node.OnMeasurement(0, 0.0, Eigen::Vector2d(0, 0));
  EXPECT_FALSE(held->stepped);
  EXPECT_TRUE(held->publish_control);
  EXPECT_TRUE(held->action->u.isZero(0.0));
  node.set_auto(true);
  node.OnDisturbance(1, kD);
  const auto stepped = node.OnMeasurement(1, 3.0, Eigen::Vector2d(0, 0));
  EXPECT_TRUE(stepped->stepped);
  EXPECT_EQ(*stepped->setpoint, Eigen::Vector2d(1.0, 0.0));
  EXPECT_GT(stepped->action->u.cwiseAbs().maxCoeff(), 0.0);  // it moves towards the set point
}

TEST(ControlAdapterTest, FillsTheWireFromTheNodeOutput) {
  ControllerNode node = MakeNode();
  node.OnSetPoint(Eigen::Vector2d(0.5, -0.5));
  node.OnDisturbance(7, kD);
  const auto out = node.OnMeasurement(7, 21.0, Eigen::Vector2d(0.1, 0.2));
  neurodmc::ControlAction control;
  FillControlAction(*out, "loop-a", &control);
  EXPECT_EQ(control.loop_id().to_string(), "loop-a");
  EXPECT_EQ(control.sequence_number(), 7u);
  EXPECT_EQ(control.sample_time(), 21.0);
  ASSERT_EQ(control.u().size(), 2u);
  EXPECT_EQ(control.u()[0], out->action->u(0));
  EXPECT_EQ(control.u_dmc()[1], out->action->dmc.u_dmc(1));
  neurodmc::ControllerStatus status;
  FillControllerStatus(*out, node, "loop-a", 1.5, &status);
  EXPECT_EQ(status.setpoint(), (std::vector<double>{0.5, -0.5}));
  EXPECT_EQ(status.delta_u_disturbance()[0], out->action->dmc.delta_u_disturbance(0));
  EXPECT_TRUE(status.accepted());
  EXPECT_EQ(status.samples(), 1u);
  EXPECT_EQ(status.compute_time_us(), 1.5);
}

}  // namespace
}  // namespace neurodmc::controller
