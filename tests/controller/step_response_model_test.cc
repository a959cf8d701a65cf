#include "controller/step_response_model.h"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include "tests/controller/wood_berry_fixture.h"
#include "tools/modeling/plant_step_response.h"

namespace neurodmc::controller {
namespace {

using modeling::SampleStepResponse;

using testing::kWoodBerrySampleTime;
using testing::WoodBerryPaper;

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
  for (const char* column : {"y1:x1", "y1:u", "y:u1", "y1u1", "y1:u1x", "Y1:u1", "y+1:u1", "y-1:u1",
                             "y1:d 1", "y99999999999:u1"}) {
    expect_error(std::string("time,") + column + "\n1,0.5\n", "is not of the form yI:uJ");
  }
  expect_error("time,y0:u1\n1,0.5\n", "1-based");
  // Found by tests/fuzz: y9:u349451202 overflowed ny · (nu + nd).
  expect_error("time,y9:u349451202\n1,0.5\n", "an index above the 1 elements");
  // Found by tests/fuzz: no MV column let Validate's invalid_argument out.
  expect_error("time,y1:d1\n3,1.4\n", "broken.csv:1");
  expect_error("time,y1:u1,y2:u2\n1,0.5,0.1\n", "every one");
  expect_error("time,y1:u1\n1,0.5\n2,nan\n", "broken.csv:3");
  expect_error("time,y1:u1\n1,0.5\n3,0.7\n", "times must be");
  EXPECT_THROW(ReadStepResponseCsv("/nonexistent/model.csv"), std::runtime_error);
}

}  // namespace
}  // namespace neurodmc::controller
