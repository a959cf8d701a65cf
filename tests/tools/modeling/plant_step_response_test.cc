#include "tools/modeling/plant_step_response.h"

#include <gtest/gtest.h>

#include <cmath>

#include "plant/transfer_function_plant.h"
#include "tests/controller/wood_berry_fixture.h"

namespace neurodmc::modeling {
namespace {

using controller::StepResponseModel;
using testing::kWoodBerrySampleTime;
using testing::WoodBerryPaper;

TEST(PlantStepResponseTest, SampledMatchesAnalyticStepResponse) {
  const plant::TransferFunctionMatrix tf = WoodBerryPaper();
  const StepResponseModel model = SampleStepResponse(tf, kWoodBerrySampleTime, 50);
  EXPECT_EQ(model.num_outputs(), 2);
  EXPECT_EQ(model.num_inputs(), 2);
  EXPECT_EQ(model.num_disturbances(), 1);
  // S_1 of y1/u1 (θ = 1 min): 12.8 (1 − e^{−2/16.7}).
  EXPECT_NEAR(model.input_step(1)(0, 0), 12.8 * (1.0 - std::exp(-2.0 / 16.7)), 1e-13);
  EXPECT_EQ(model.input_step(2)(1, 0), 0.0);  // y2/u1 has θ = 7 min > 6 min
  EXPECT_GT(model.input_step(3)(1, 0), 0.0);
  EXPECT_NEAR(model.disturbance_step(50)(1, 0), 4.9, 1e-4);
}

// Perturbing the simulated plant is a second, independent way to the same model.
TEST(PlantStepResponseTest, MeasuredFromPlantMatchesSampled) {
  const plant::TransferFunctionMatrix tf = WoodBerryPaper();
  plant::TransferFunctionPlant plant(tf, kWoodBerrySampleTime);
  const StepResponseModel measured = MeasureStepResponse(plant, 80, Eigen::Vector3d(0.5, 0.5, 2.0));
  const StepResponseModel sampled = SampleStepResponse(tf, kWoodBerrySampleTime, 80);
  EXPECT_TRUE(measured.input_steps.isApprox(sampled.input_steps, 1e-12));
  EXPECT_TRUE(measured.disturbance_steps.isApprox(sampled.disturbance_steps, 1e-12));
  EXPECT_TRUE(plant.output().isZero(0.0));  // left at rest
}

}  // namespace
}  // namespace neurodmc::modeling
