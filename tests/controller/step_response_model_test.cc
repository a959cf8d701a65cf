#include "controller/step_response_model.h"

#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "plant/transfer_function_plant.h"
#include "tests/controller/wood_berry_fixture.h"

namespace neurodmc::controller {
namespace {

using testing::kWoodBerrySampleTime;
using testing::WoodBerryPaper;

TEST(StepResponseModelTest, SampledMatchesAnalyticStepResponse) {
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
TEST(StepResponseModelTest, MeasuredFromPlantMatchesSampled) {
  const plant::TransferFunctionMatrix tf = WoodBerryPaper();
  plant::TransferFunctionPlant plant(tf, kWoodBerrySampleTime);
  const StepResponseModel measured =
      MeasureStepResponse(plant, 80, Eigen::Vector3d(0.5, 0.5, 2.0));
  const StepResponseModel sampled = SampleStepResponse(tf, kWoodBerrySampleTime, 80);
  EXPECT_TRUE(measured.input_steps.isApprox(sampled.input_steps, 1e-12));
  EXPECT_TRUE(measured.disturbance_steps.isApprox(sampled.disturbance_steps, 1e-12));
  EXPECT_TRUE(plant.output().isZero(0.0));  // left at rest
}

TEST(StepResponseModelTest, TruncationResidualShrinksWithHorizon) {
  const plant::TransferFunctionMatrix tf = WoodBerryPaper();
  const double short_horizon = SampleStepResponse(tf, 3.0, 30).TruncationResidual();
  const double long_horizon = SampleStepResponse(tf, 3.0, 200).TruncationResidual();
  EXPECT_GT(short_horizon, 1e-2);
  EXPECT_LT(long_horizon, 1e-10);
}

TEST(StepResponseModelTest, CsvRoundTripIsExact) {
  const StepResponseModel model = SampleStepResponse(WoodBerryPaper(), 3.0, 40);
  const std::string path = ::testing::TempDir() + "model.csv";
  WriteStepResponseCsv(model, path);
  const StepResponseModel read = ReadStepResponseCsv(path);
  EXPECT_EQ(read.sample_time, 3.0);
  EXPECT_EQ(read.horizon, 40);
  EXPECT_EQ(read.input_steps, model.input_steps);
  EXPECT_EQ(read.disturbance_steps, model.disturbance_steps);
}

TEST(StepResponseModelTest, CsvErrorsNameTheProblem) {
  const std::string path = ::testing::TempDir() + "broken.csv";
  auto expect_error = [&](const std::string& text, const std::string& fragment) {
    std::ofstream(path) << text;
    try {
      ReadStepResponseCsv(path);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error("k,y1:u1\n1,0.5\n", "'time'");
  expect_error("time,y1:x1\n1,0.5\n", "yI:uJ");
  expect_error("time,y1:u1,y2:u2\n1,0.5,0.1\n", "every one");
  expect_error("time,y1:u1\n1,0.5\n2,nan\n", "broken.csv:3");
  expect_error("time,y1:u1\n1,0.5\n3,0.7\n", "times must be");
  EXPECT_THROW(ReadStepResponseCsv("/nonexistent/model.csv"), std::runtime_error);
}

}  // namespace
}  // namespace neurodmc::controller
