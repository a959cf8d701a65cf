#include "tools/bench/echo_source.h"

#include <gtest/gtest.h>

namespace neurodmc::bench {
namespace {

TEST(EchoSourceTest, SendsTheLoopsLatestMessagesUnderItsOwnSequence) {
  plant::PlantSample latest;  // the loop has published nothing yet
  plant::PlantSample initial;
  initial.measurement = Eigen::VectorXd::Constant(2, 96.25);
  initial.disturbance = Eigen::VectorXd::Constant(1, 2.45);
  EchoSource source(latest, initial, 7, 3.0);
  EXPECT_EQ(source.shape().samples, 7);
  EXPECT_EQ(source.shape().cycle_length, 0);

  plant::PlantSample sample;
  source.Fill(0, &sample);
  EXPECT_EQ(sample.measurement, initial.measurement);
  EXPECT_EQ(sample.disturbance, initial.disturbance);
  EXPECT_EQ(sample.setpoint.size(), 0);  // the echo has no set point reader

  latest.sequence_number = 40;
  latest.measurement = Eigen::VectorXd::Constant(2, 1.5);
  latest.disturbance = Eigen::VectorXd::Constant(1, -0.5);
  latest.setpoint = Eigen::VectorXd::Constant(2, 3.0);
  source.Fill(5, &sample);
  EXPECT_EQ(sample.sequence_number, 5u);
  EXPECT_DOUBLE_EQ(sample.sample_time, 15.0);
  EXPECT_EQ(sample.measurement, latest.measurement);
  EXPECT_EQ(sample.disturbance, latest.disturbance);
  EXPECT_EQ(sample.setpoint.size(), 0);
  EXPECT_EQ(sample.output_deviation.size(), 0);
  EXPECT_EQ(source.Apply(5, Eigen::VectorXd::Zero(2)), plant::AdvanceStatus::kOk);
}

}  // namespace
}  // namespace neurodmc::bench
