// The controller node: pairing, rejection, holding, and engineering units (absolute values
// in and out, deviations inside).
#include "controller/controller_node.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/controller/wood_berry_fixture.h"
#include "tests/support/malloc_counter.h"

namespace neurodmc::controller {
namespace {

ControllerNode MakeNode() { return ControllerNode(testing::WoodBerryNeuralDmc(false), true); }

const Eigen::VectorXd kFixedD = Eigen::VectorXd::Constant(1, 0.3);

TEST(ControllerNodeTest, PairsMeasurementAndDisturbanceInEitherOrder) {
  ControllerNode node = MakeNode();
  EXPECT_FALSE(node.OnDisturbance(0, kFixedD).has_value());
  const auto first = node.OnMeasurement(0, 0.0, Eigen::Vector2d(0.1, 0.2));
  ASSERT_TRUE(first && first->stepped);
  EXPECT_FALSE(node.OnMeasurement(1, 3.0, Eigen::Vector2d(0.1, 0.2)).has_value());  // waits
  const auto second = node.OnDisturbance(1, kFixedD);
  ASSERT_TRUE(second && second->stepped);
  EXPECT_EQ(second->sequence_number, 1u);
  EXPECT_EQ(node.counters().samples, 2u);
}

TEST(ControllerNodeTest, RejectsBadSamplesAndHoldsTheMvs) {
  ControllerNode node = MakeNode();
  node.OnDisturbance(0, kFixedD);
  ASSERT_TRUE(node.OnMeasurement(0, 0.0, Eigen::Vector2d(0.5, 0.2))->stepped);
  const Eigen::VectorXd held = node.last_step().u;
  const auto wrong = node.OnMeasurement(1, 3.0, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(wrong->rejection, Rejection::kWrongLength);
  EXPECT_TRUE(wrong->publish_control);
  EXPECT_EQ(wrong->step->u, held);
  EXPECT_EQ(node.OnMeasurement(2, 6.0, Eigen::Vector2d(NAN, 0))->rejection, Rejection::kNonFinite);
  const auto duplicate = node.OnMeasurement(0, 0.0, Eigen::Vector2d(0, 0));
  EXPECT_EQ(duplicate->rejection, Rejection::kDuplicate);
  EXPECT_FALSE(duplicate->stepped);
  EXPECT_TRUE(duplicate->publish_control);  // the same answer again, for a plant that lost it
  node.OnDisturbance(5, kFixedD);
  ASSERT_TRUE(node.OnMeasurement(5, 15.0, Eigen::Vector2d(0, 0))->stepped);
  EXPECT_EQ(node.OnMeasurement(4, 12.0, Eigen::Vector2d(0, 0))->rejection, Rejection::kOutOfOrder);
  EXPECT_FALSE(node.OnDisturbance(6, Eigen::Vector2d(1, 1)).has_value());  // bad disturbance first
  EXPECT_EQ(node.OnMeasurement(6, 18.0, Eigen::Vector2d(0, 0))->rejection, Rejection::kWrongLength);
  EXPECT_EQ(node.counters().rejected, 4u);  // not the duplicate: a re-offer is no bad sample
  EXPECT_EQ(node.counters().samples, 2u);
}

// Found by tests/fuzz: the sample time is echoed, so a NaN or an infinity in it went out in
// the answer. It is rejected like a non-finite value, and the answer carries 0.
TEST(ControllerNodeTest, ANonFiniteSampleTimeIsRejectedAndNotEchoed) {
  for (const double bad : {NAN, INFINITY, -INFINITY}) {
    ControllerNode node = MakeNode();
    node.OnDisturbance(0, kFixedD);
    const auto triggered = node.OnMeasurement(0, bad, Eigen::Vector2d(0.1, 0.2));
    ASSERT_TRUE(triggered.has_value());
    EXPECT_EQ(triggered->rejection, Rejection::kNonFinite);
    EXPECT_FALSE(triggered->stepped);
    EXPECT_EQ(triggered->sample_time, 0.0);
    const NodeOutput clocked = node.StepOn(1, bad, Eigen::Vector2d(0.1, 0.2), kFixedD);
    EXPECT_EQ(clocked.rejection, Rejection::kNonFinite);
    EXPECT_EQ(clocked.sample_time, 0.0);
    EXPECT_EQ(node.counters().rejected, 2u);
    EXPECT_EQ(node.counters().samples, 0u);
  }
}

// A plant killed and started again does not end its run: it starts at sample 0 and
// re-offers it until answered. The first offer is an old sample (dropped); the second is a
// new run, answered at once with the disturbance 0 that came before it.
TEST(ControllerNodeTest, APlantRestartedWithoutEndingItsRunIsANewRunAtItsSecondOffer) {
  ControllerNode node = MakeNode();
  for (std::uint64_t k = 0; k < 6; ++k) {
    node.OnDisturbance(k, kFixedD);
    ASSERT_TRUE(node.OnMeasurement(k, 3.0 * k, Eigen::Vector2d(0.1, 0.2))->stepped);
  }
  EXPECT_EQ(node.new_runs(), 0u);
  node.OnDisturbance(0, kFixedD);
  const auto first = node.OnMeasurement(0, 0.0, Eigen::Vector2d(0.1, 0.2));
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->rejection, Rejection::kOutOfOrder);
  EXPECT_FALSE(first->publish_control);
  node.OnDisturbance(0, kFixedD);
  const auto second = node.OnMeasurement(0, 0.0, Eigen::Vector2d(0.1, 0.2));
  ASSERT_TRUE(second.has_value());
  EXPECT_TRUE(second->stepped);
  EXPECT_EQ(node.new_runs(), 1u);
  node.OnDisturbance(1, kFixedD);
  EXPECT_TRUE(node.OnMeasurement(1, 3.0, Eigen::Vector2d(0.1, 0.2))->stepped);
  EXPECT_EQ(node.counters().samples, 8u);
  // An old sample other than 0, however often offered, is never taken for a new run.
  for (std::uint64_t k = 2; k < 4; ++k) {
    node.OnDisturbance(k, kFixedD);
    ASSERT_TRUE(node.OnMeasurement(k, 3.0 * k, Eigen::Vector2d(0.1, 0.2))->stepped);
  }
  for (int offer = 0; offer < 3; ++offer) {
    EXPECT_EQ(node.OnMeasurement(2, 6.0, Eigen::Vector2d(0.1, 0.2))->rejection,
              Rejection::kOutOfOrder);
  }
  EXPECT_EQ(node.new_runs(), 1u);
}

TEST(ControllerNodeTest, NewerMeasurementSupersedesOneStillWaiting) {
  ControllerNode node = MakeNode();
  EXPECT_FALSE(node.OnMeasurement(0, 0.0, Eigen::Vector2d(0, 0)).has_value());
  const auto superseded = node.OnMeasurement(1, 3.0, Eigen::Vector2d(0, 0));
  ASSERT_TRUE(superseded.has_value());
  EXPECT_EQ(superseded->rejection, Rejection::kSuperseded);
  EXPECT_EQ(superseded->sequence_number, 0u);
  EXPECT_TRUE(node.OnDisturbance(1, kFixedD)->stepped);
}

TEST(ControllerNodeTest, ReofferedSampleReplacesTheWaitingOne) {
  ControllerNode node = MakeNode();
  EXPECT_FALSE(node.OnMeasurement(0, 0.0, Eigen::Vector2d(0, 0)).has_value());
  EXPECT_FALSE(node.OnMeasurement(0, 0.0, Eigen::Vector2d(0, 0)).has_value());  // again
  EXPECT_TRUE(node.OnDisturbance(0, kFixedD)->stepped);
  EXPECT_EQ(node.counters().rejected, 0u);
}

TEST(ControllerNodeTest, AfterTheEndOfARunTheNextRunStartsAgainAtSampleZero) {
  ControllerNode node = MakeNode();
  for (std::uint64_t k = 0; k < 3; ++k) {
    node.OnDisturbance(k, kFixedD);
    ASSERT_TRUE(node.OnMeasurement(k, 3.0 * k, Eigen::Vector2d(0, 0))->stepped);
  }
  EXPECT_EQ(node.OnMeasurement(0, 0.0, Eigen::Vector2d(0, 0))->rejection, Rejection::kOutOfOrder);
  node.EndRun();
  node.OnDisturbance(0, kFixedD);
  const auto first = node.OnMeasurement(0, 0.0, Eigen::Vector2d(0, 0));
  ASSERT_TRUE(first.has_value());
  EXPECT_TRUE(first->stepped);
  EXPECT_EQ(node.counters().samples, 4u);
  EXPECT_EQ(node.counters().rejected, 1u);
}

TEST(ControllerNodeTest, ManualHoldsAndSetPointIsChecked) {
  ControllerNode node = MakeNode();
  EXPECT_FALSE(node.OnSetPoint(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(node.OnSetPoint(Eigen::Vector2d(1.0, 0.0)));
  node.set_auto(false);
  node.OnDisturbance(0, kFixedD);
  const auto held = node.OnMeasurement(0, 0.0, Eigen::Vector2d(0, 0));
  EXPECT_FALSE(held->stepped);
  EXPECT_TRUE(held->publish_control);
  EXPECT_TRUE(held->step->u.isZero(0.0));
  node.set_auto(true);
  node.OnDisturbance(1, kFixedD);
  const auto stepped = node.OnMeasurement(1, 3.0, Eigen::Vector2d(0, 0));
  EXPECT_TRUE(stepped->stepped);
  EXPECT_EQ(*stepped->setpoint, Eigen::Vector2d(1.0, 0.0));
  EXPECT_GT(stepped->step->u.cwiseAbs().maxCoeff(), 0.0);  // it moves towards the set point
}

// A lossy network: samples 6 and 7 never reach the node (lost, or overtaken and dropped as
// out of order). The plant ran them on the MVs it held, so the DMC's record passes them with
// no move, as a node in manual does over samples it sees: both then plan sample 8 alike. The
// sample after the gap is not learned from, and the gap is counted.
TEST(ControllerNodeTest, SamplesThatNeverCameArePassedWithTheMvsHeldAndNotLearnedFrom) {
  ControllerNode lossy(testing::WoodBerryNeuralDmc(true), true);
  ControllerNode seen(testing::WoodBerryNeuralDmc(true), true);
  const auto y = [](std::uint64_t k) {
    return Eigen::Vector2d(0.05 * static_cast<double>(k), -0.02 * static_cast<double>(k));
  };
  const auto d = [](std::uint64_t k) {
    return Eigen::VectorXd::Constant(1, 0.1 * static_cast<double>(k % 3));
  };
  Eigen::VectorXd sent = Eigen::VectorXd::Zero(2);  // the MVs in force before sample 0
  for (std::uint64_t k = 0; k < 6; ++k) {
    for (ControllerNode* node : {&lossy, &seen}) {
      node->OnDisturbance(k, d(k));
      const auto out = node->OnMeasurement(k, 3.0 * k, y(k), sent);
      ASSERT_TRUE(out && out->stepped) << k;
    }
    sent = lossy.u();
  }
  seen.set_auto(false);
  for (std::uint64_t k = 6; k < 8; ++k) {
    seen.OnDisturbance(k, d(8));
    ASSERT_TRUE(seen.OnMeasurement(k, 3.0 * k, y(k), sent)->publish_control);
  }
  seen.set_auto(true);
  const std::vector<Eigen::MatrixXd> weights_before =
      lossy.controller().learner().network().weights();
  for (ControllerNode* node : {&lossy, &seen}) {
    node->OnDisturbance(8, d(8));
    ASSERT_TRUE(node->OnMeasurement(8, 24.0, y(8), sent)->stepped);
  }
  EXPECT_EQ(lossy.skipped_samples(), 2u);
  EXPECT_EQ(seen.skipped_samples(), 0u);
  const Eigen::VectorXd& a = lossy.controller().dmc().free_response();
  const Eigen::VectorXd& b = seen.controller().dmc().free_response();
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + b.cwiseAbs().maxCoeff()));
  EXPECT_EQ(lossy.controller().learner().network().weights(), weights_before);
  // The next sample follows the one used: learned from again.
  lossy.OnDisturbance(9, d(9));
  ASSERT_TRUE(lossy.OnMeasurement(9, 27.0, y(9), lossy.u())->stepped);
  EXPECT_NE(lossy.controller().learner().network().weights(), weights_before);
}

// A disturbance overtaken on the way arrives after a newer one: it must not replace it, or
// the newer measurement would wait for a disturbance it already had.
TEST(ControllerNodeTest, AnOvertakenDisturbanceDoesNotReplaceTheNewerOne) {
  ControllerNode node = MakeNode();
  node.OnDisturbance(4, kFixedD);
  ASSERT_TRUE(node.OnMeasurement(4, 12.0, Eigen::Vector2d(0, 0))->stepped);
  node.OnDisturbance(6, kFixedD);
  EXPECT_FALSE(node.OnDisturbance(5, kFixedD).has_value());  // late, and older than 6
  const auto out = node.OnMeasurement(6, 18.0, Eigen::Vector2d(0, 0));
  ASSERT_TRUE(out.has_value());
  EXPECT_TRUE(out->stepped);
  EXPECT_EQ(node.skipped_samples(), 1u);
}

// A measurement overtaken on the way arrives while a newer one waits for its disturbance:
// it is out of order, and the newer one still steps when its disturbance comes.
TEST(ControllerNodeTest, AnOvertakenMeasurementDoesNotSupersedeTheNewerOneWaiting) {
  ControllerNode node = MakeNode();
  node.OnDisturbance(4, kFixedD);
  ASSERT_TRUE(node.OnMeasurement(4, 12.0, Eigen::Vector2d(0, 0))->stepped);
  EXPECT_FALSE(node.OnMeasurement(6, 18.0, Eigen::Vector2d(0, 0)).has_value());  // waits
  const auto late = node.OnMeasurement(5, 15.0, Eigen::Vector2d(0, 0));
  ASSERT_TRUE(late.has_value());
  EXPECT_EQ(late->rejection, Rejection::kOutOfOrder);
  EXPECT_EQ(late->sequence_number, 5u);
  EXPECT_FALSE(late->publish_control);
  const auto out = node.OnDisturbance(6, kFixedD);
  ASSERT_TRUE(out.has_value());
  EXPECT_TRUE(out->stepped);
  EXPECT_EQ(out->sequence_number, 6u);
}

NeuralDmc MakeNeuralDmc() { return testing::WoodBerryNeuralDmc(false); }

OperatingPoint WoodBerryPoint() {
  return {Eigen::Vector2d(96.25, 0.5), Eigen::Vector2d(1.95, 1.71),
          Eigen::VectorXd::Constant(1, 2.45), false, false};
}

// Runs a few samples through a node and returns the MVs it sends.
std::vector<Eigen::VectorXd> RunFiveSamples(ControllerNode& node, const Eigen::Vector2d& y_offset,
                                            double d_offset, const Eigen::Vector2d& setpoint) {
  node.OnSetPoint(setpoint);
  std::vector<Eigen::VectorXd> sent;
  for (std::uint64_t k = 0; k < 5; ++k) {
    node.OnDisturbance(k, Eigen::VectorXd::Constant(1, d_offset + 0.1 * static_cast<double>(k)));
    const auto out =
        node.OnMeasurement(k, 3.0 * static_cast<double>(k),
                           y_offset + Eigen::Vector2d(0.02 * static_cast<double>(k), -0.01));
    EXPECT_TRUE(out && out->stepped);
    sent.push_back(*out->u);
  }
  return sent;
}

TEST(ControllerNodeTest, AbsoluteValuesGiveTheDeviationRunShiftedByTheOperatingPoint) {
  ControllerNode deviations(MakeNeuralDmc(), false);  // the zero point: the wire carries deviations
  ControllerNode absolute(MakeNeuralDmc(), false, WoodBerryPoint());
  const OperatingPoint p = WoodBerryPoint();
  const auto u_dev =
      RunFiveSamples(deviations, Eigen::Vector2d::Zero(), 0.0, Eigen::Vector2d(0.3, -0.1));
  const auto u_abs = RunFiveSamples(absolute, p.outputs, p.disturbances[0],
                                    p.outputs + Eigen::Vector2d(0.3, -0.1));
  ASSERT_EQ(u_dev.size(), u_abs.size());
  for (std::size_t k = 0; k < u_dev.size(); ++k) {
    EXPECT_LT(((u_abs[k] - p.inputs) - u_dev[k]).cwiseAbs().maxCoeff(), 1e-12) << "sample " << k;
  }
  EXPECT_GT(u_dev.back().norm(), 1e-3);  // the comparison is not between zeros
}

TEST(ControllerNodeTest, WithoutASetPointItHoldsTheOperatingPointAndSendsItsMvs) {
  ControllerNode node(MakeNeuralDmc(), false, WoodBerryPoint());
  EXPECT_EQ(node.u(), WoodBerryPoint().inputs);  // before any step: the operating MVs
  node.OnDisturbance(0, WoodBerryPoint().disturbances);
  const auto out = node.OnMeasurement(0, 0.0, WoodBerryPoint().outputs);
  ASSERT_TRUE(out && out->stepped);
  EXPECT_EQ(*out->setpoint, WoodBerryPoint().outputs);
  EXPECT_LT((*out->u - WoodBerryPoint().inputs).cwiseAbs().maxCoeff(), 1e-15);  // at rest: no move
}

TEST(ControllerNodeTest, CaptureTakesTheFirstSampleAsTheOperatingPointBumplessly) {
  OperatingPoint point = WoodBerryPoint();
  point.capture_outputs = true;
  point.capture_disturbances = true;
  ControllerNode node(MakeNeuralDmc(), false, point);
  const Eigen::Vector2d where(95.1, 0.93);  // wherever the plant happens to be
  node.OnDisturbance(0, Eigen::VectorXd::Constant(1, 2.61));
  const auto out = node.OnMeasurement(0, 0.0, where);
  ASSERT_TRUE(out && out->stepped);
  EXPECT_EQ(node.operating_point().outputs, where);
  EXPECT_EQ(node.operating_point().disturbances[0], 2.61);
  EXPECT_EQ(*out->setpoint, where);  // it holds the plant where it was
  EXPECT_LT((*out->u - point.inputs).cwiseAbs().maxCoeff(), 1e-15);  // no bump
}

TEST(ControllerNodeTest, RefusesAPointOfTheWrongSize) {
  OperatingPoint point = WoodBerryPoint();
  point.inputs = Eigen::Vector3d::Zero();
  EXPECT_THROW(ControllerNode(MakeNeuralDmc(), false, point), std::invalid_argument);
}

// The per-sample path of the controller process: after the first pair, pairing a
// disturbance with its measurement and stepping DMC + network (learning) allocates nothing.
TEST(ControllerNodeTest, PairingAndSteppingDoNotAllocate) {
  if (!testing::MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  ControllerNode node(testing::WoodBerryNeuralDmc(true), true);
  const Eigen::VectorXd y = Eigen::Vector2d(0.1, -0.1);
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.2);
  ASSERT_TRUE(node.OnSetPoint(Eigen::Vector2d(0.5, 0.0)));
  node.OnDisturbance(0, d);
  ASSERT_TRUE(node.OnMeasurement(0, 0.0, y)->stepped);
  testing::MallocCounter counter;
  for (std::uint64_t k = 1; k <= 20; ++k) {
    // Both orders: the disturbance first, then the measurement first.
    if (k % 2 == 0) {
      ASSERT_FALSE(node.OnDisturbance(k, d).has_value());
      ASSERT_TRUE(node.OnMeasurement(k, 3.0 * static_cast<double>(k), y)->stepped);
    } else {
      ASSERT_FALSE(node.OnMeasurement(k, 3.0 * static_cast<double>(k), y).has_value());
      ASSERT_TRUE(node.OnDisturbance(k, d)->stepped);
    }
  }
  ASSERT_EQ(node.OnMeasurement(20, 60.0, y)->rejection, Rejection::kDuplicate);  // held MVs
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(node.counters().samples, 21u);
}

}  // namespace
}  // namespace neurodmc::controller

namespace neurodmc::controller {
namespace {

// Found by ClockedTest once samples that never came were passed in triggered mode: a clocked
// loop's plant may publish ten times a period, so the measurements' sequence numbers jump
// by ten from tick to tick. That is no gap: the steps equal those on consecutive numbers.
TEST(ControllerNodeTest, AClockedTickOnAJumpingSequenceNumberIsNoGap) {
  ControllerNode consecutive = MakeNode();
  ControllerNode jumping = MakeNode();
  for (std::uint64_t k = 0; k < 6; ++k) {
    const Eigen::Vector2d y(0.1 * static_cast<double>(k), -0.05);
    const NodeOutput a = consecutive.StepOn(k, 3.0 * k, y, kFixedD);
    const NodeOutput b = jumping.StepOn(10 * k, 3.0 * k, y, kFixedD);
    ASSERT_TRUE(a.stepped && b.stepped);
    EXPECT_EQ(*a.u, *b.u) << k;
  }
  EXPECT_EQ(jumping.skipped_samples(), 0u);
}

}  // namespace
}  // namespace neurodmc::controller
