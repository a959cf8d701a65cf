// A node restored from another's memory goes on exactly as the other does: the basis of a
// bumpless restart from a checkpoint.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>

#include "controller/controller_node.h"
#include "tests/controller/wood_berry_fixture.h"

namespace neurodmc::controller {
namespace {

struct Sample {
  Eigen::VectorXd y, d, applied;
};

Sample SampleAt(int k, const Eigen::VectorXd& applied) {
  return {Eigen::Vector2d(0.3 * std::sin(0.1 * k), 0.2 * std::cos(0.07 * k)),
          Eigen::VectorXd::Constant(1, 0.5 * std::sin(0.05 * k)), applied};
}

TEST(NodeMemoryTest, ARestoredNodeGoesOnBitForBit) {
  OperatingPoint point = OperatingPoint::Zero(2, 2, 1);
  point.capture_outputs = true;
  ControllerNode original(testing::WoodBerryNeuralDmc(true), true, point);
  original.OnSetPoint(Eigen::Vector2d(0.5, -0.2));
  Eigen::VectorXd applied = Eigen::Vector2d(0.1, 0.2);
  for (int k = 0; k < 60; ++k) {
    const Sample s = SampleAt(k, applied);
    original.OnDisturbance(static_cast<std::uint64_t>(k), s.d);
    const auto out = original.OnMeasurement(static_cast<std::uint64_t>(k), 3.0 * k, s.y, s.applied);
    ASSERT_TRUE(out && out->stepped);
    if (k % 7 != 3) applied = *out->u;  // some held
  }
  // The restarted one: built from the scenario again, with the weights of the checkpoint.
  ControllerNode restarted(testing::WoodBerryNeuralDmc(true), false, point);
  restarted.mutable_controller().mutable_learner().mutable_network() =
      original.controller().learner().network();
  restarted.Restore(original.memory());
  for (int k = 60; k < 120; ++k) {
    const Sample s = SampleAt(k, applied);
    original.OnDisturbance(static_cast<std::uint64_t>(k), s.d);
    restarted.OnDisturbance(static_cast<std::uint64_t>(k), s.d);
    const auto a = original.OnMeasurement(static_cast<std::uint64_t>(k), 3.0 * k, s.y, s.applied);
    const auto b = restarted.OnMeasurement(static_cast<std::uint64_t>(k), 3.0 * k, s.y, s.applied);
    ASSERT_TRUE(a && b && a->stepped && b->stepped);
    ASSERT_EQ(*a->u, *b->u) << "sample " << k;
    ASSERT_EQ(a->step->u_network, b->step->u_network) << "sample " << k;
    if (k % 7 != 3) applied = *a->u;
  }
  EXPECT_EQ(original.controller().learner().network().weights(),
            restarted.controller().learner().network().weights());
  EXPECT_EQ(restarted.counters().samples, original.counters().samples);
  EXPECT_TRUE(restarted.learning());
}

TEST(NodeMemoryTest, AMemoryOfOtherSizesIsRefusedAndChangesNothing) {
  ControllerNode node(testing::WoodBerryNeuralDmc(true), true);
  NodeMemory memory = node.memory();
  memory.learner->previous_pass.pop_back();
  const DmcMemory before = node.controller().dmc().memory();
  EXPECT_THROW(node.Restore(memory), std::invalid_argument);
  EXPECT_EQ(node.controller().dmc().memory().free_response, before.free_response);
  NodeMemory no_network = node.memory();
  no_network.learner.reset();
  EXPECT_THROW(node.Restore(no_network), std::invalid_argument);
}

}  // namespace
}  // namespace neurodmc::controller
