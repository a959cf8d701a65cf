#include "plant/app/simulated_plant_source.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "tools/config/plant_file.h"
#include "tools/config/plant_scenario.h"

namespace neurodmc::plant {
namespace {

const std::string kScenario = std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/wood_berry.yaml";

SteadyState SteadyOf(const config::PlantFile& file) {
  const auto steady = config::SteadyStateOf(file);
  return {steady.outputs, steady.inputs, steady.disturbances};
}

TEST(SimulatedPlantSourceTest, PublishesAbsoluteValuesAndKeepsTheDeviationsForTheIse) {
  const config::PlantScenario scenario = config::LoadPlantScenario(kScenario);
  auto plant = config::MakePlant(scenario.plant);
  auto reference = config::MakePlant(scenario.plant);  // the same simulator, run by hand
  RunSchedule schedule(scenario, PatternKind::kTraining);
  const SteadyState steady = SteadyOf(scenario.plant);
  SimulatedPlantSource source(*plant, schedule, steady, {4, 1, 0.3});

  const SourceShape shape = source.shape();
  EXPECT_EQ(shape.samples, 4);
  EXPECT_EQ(shape.cycle_length, schedule.cycle_samples());
  EXPECT_EQ(shape.num_outputs, 2);
  EXPECT_EQ(shape.num_inputs, 2);
  EXPECT_DOUBLE_EQ(shape.sample_time, 3.0);
  EXPECT_DOUBLE_EQ(source.TickSeconds(3), 0.9);

  const Eigen::VectorXd u = steady.inputs + Eigen::VectorXd::Constant(2, 0.1);
  PlantSample sample;
  for (long k = 0; k < 4; ++k) {
    source.Fill(k, &sample);
    const SignalSchedule& cycle = schedule.Cycle(0);
    const Eigen::VectorXd r = cycle.setpoint.row(static_cast<int>(k)).transpose();
    const Eigen::VectorXd d = cycle.disturbance.row(static_cast<int>(k)).transpose();
    EXPECT_EQ(sample.sequence_number, static_cast<std::uint64_t>(k));
    EXPECT_DOUBLE_EQ(sample.sample_time, 3.0 * k);
    EXPECT_EQ(sample.output_deviation, reference->output());
    EXPECT_EQ(sample.measurement, steady.outputs + reference->output());
    EXPECT_EQ(sample.setpoint_deviation, r);
    EXPECT_EQ(sample.setpoint, steady.outputs + r);
    EXPECT_EQ(sample.disturbance, steady.disturbances + d);
    EXPECT_TRUE(sample.control_due);
    EXPECT_FALSE(sample.status_answers);
    ASSERT_EQ(source.Apply(k, u), AdvanceStatus::kOk);
    ASSERT_EQ(reference->Advance(u - steady.inputs, d), AdvanceStatus::kOk);
  }
  EXPECT_NE(plant->output(), Eigen::VectorXd::Zero(2));  // it moved
}

TEST(SimulatedPlantSourceTest, SubstepsPublishSeveralTimesPerScheduledSample) {
  const config::PlantScenario scenario = config::LoadPlantScenario(kScenario);
  config::PlantFile fast = scenario.plant;
  fast.sample_time /= 3;
  auto plant = config::MakePlant(fast);
  RunSchedule schedule(scenario, PatternKind::kTraining);
  SimulatedPlantSource source(*plant, schedule, SteadyOf(scenario.plant), {2, 3, 0.1});
  EXPECT_EQ(source.shape().samples, 6);
  EXPECT_EQ(source.shape().cycle_length, 3 * schedule.cycle_samples());
  PlantSample sample;
  source.Fill(4, &sample);  // the second scheduled sample
  EXPECT_EQ(sample.sequence_number, 4u);
  EXPECT_DOUBLE_EQ(sample.sample_time, 4.0);
  EXPECT_EQ(sample.setpoint_deviation, schedule.Cycle(0).setpoint.row(1).transpose());
  EXPECT_FALSE(sample.control_due);
}

TEST(SimulatedPlantSourceTest, MeasurementNoiseGoesOnTheWireOnlyNotIntoTheIse) {
  const config::PlantScenario scenario = config::LoadPlantScenario(kScenario);
  auto plant = config::MakePlant(scenario.plant);
  RunSchedule schedule(scenario, PatternKind::kTraining);
  const SteadyState steady = SteadyOf(scenario.plant);
  MeasurementNoise noise({0.1}, 2, 7);
  SimulatedPlantSource source(*plant, schedule, steady, {1, 1, 0.0}, &noise);
  PlantSample sample;
  source.Fill(0, &sample);
  EXPECT_EQ(sample.output_deviation, Eigen::VectorXd::Zero(2));
  EXPECT_NE(sample.measurement, steady.outputs);
}

TEST(SimulatedPlantSourceTest, ASteadyStateOfAnotherSizeIsRefused) {
  const config::PlantScenario scenario = config::LoadPlantScenario(kScenario);
  auto plant = config::MakePlant(scenario.plant);
  RunSchedule schedule(scenario, PatternKind::kTraining);
  SteadyState steady = SteadyOf(scenario.plant);
  steady.inputs = Eigen::VectorXd::Zero(3);
  try {
    SimulatedPlantSource source(*plant, schedule, steady, {1, 1, 0.0});
    FAIL() << "accepted 3 inputs for 2";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inputs 3 of 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace neurodmc::plant
