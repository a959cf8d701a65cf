#include "plant/transfer_function_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "tests/support/malloc_counter.h"

namespace neurodmc::plant {
namespace {

// The paper's Wood-Berry column (Eq. 14): MVs reflux, steam; disturbance feed.
TransferFunctionMatrix WoodBerry() {
  return TransferFunctionMatrix(2, 2, 1,
                                {{12.8, 16.7, 1.0},
                                 {-18.9, 21.0, 3.0},
                                 {3.8, 14.9, 8.0},
                                 {6.6, 10.9, 7.0},
                                 {-19.8, 14.4, 3.0},
                                 {4.9, 13.2, 3.0}});
}

// A unit step held from t = 0 gives K(1 − e^{−(t−θ)/τ}) exactly at every sample, for
// dead times that are and are not whole samples.
TEST(TransferFunctionPlantTest, StepMatchesAnalyticResponseAtEverySample) {
  for (double sample_time : {3.0, 0.7, 2.5}) {
    const TransferFunctionMatrix model = WoodBerry();
    for (int column = 0; column < model.num_columns(); ++column) {
      TransferFunctionPlant plant(model, sample_time);
      Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
      Eigen::VectorXd d = Eigen::VectorXd::Zero(1);
      if (column < 2)
        u(column) = 1.0;
      else
        d(column - 2) = 1.0;
      for (int k = 1; k <= 200; ++k) {
        ASSERT_EQ(plant.Advance(u, d), AdvanceStatus::kOk);
        for (int row = 0; row < 2; ++row) {
          const double expected = model.at(row, column).StepResponse(k * sample_time);
          EXPECT_NEAR(plant.output()(row), expected, 1e-12 * (1.0 + std::abs(expected)))
              << "T=" << sample_time << " column " << column << " row " << row << " k " << k;
        }
      }
    }
  }
}

// Any held input is a sum of steps, so the response to a random sequence is the
// superposition of analytic step responses.
TEST(TransferFunctionPlantTest, ArbitraryInputMatchesSuperpositionOfSteps) {
  const TransferFunctionMatrix model(3, 2, 2,
                                     {{1.5, 4.0, 0.3},
                                      {-2.0, 7.5, 2.2},
                                      {0.7, 3.0, 5.9},
                                      {0.0, 1.0, 0.0},
                                      {0.4, 9.0, 0.0},
                                      {3.0, 2.0, 1.1},
                                      {-1.0, 5.0, 4.4},
                                      {2.5, 6.0, 0.05},
                                      {-0.3, 0.5, 0.75},
                                      {1.2, 12.0, 3.3},
                                      {0.9, 2.5, 2.0},
                                      {-4.0, 8.0, 6.6}});
  const double sample_time = 1.0;
  TransferFunctionPlant plant(model, sample_time);
  const int samples = 60;
  Eigen::MatrixXd inputs(samples, 4);
  for (int k = 0; k < samples; ++k) {
    for (int c = 0; c < 4; ++c) inputs(k, c) = std::sin(0.37 * k + 1.3 * c) + 0.1 * c;
  }
  for (int k = 0; k < samples; ++k) {
    ASSERT_EQ(plant.Advance(inputs.row(k).head(2).transpose(), inputs.row(k).tail(2).transpose()),
              AdvanceStatus::kOk);
    const double t = (k + 1) * sample_time;
    for (int row = 0; row < 3; ++row) {
      double expected = 0.0;
      for (int c = 0; c < 4; ++c) {
        for (int j = 0; j <= k; ++j) {
          const double change = inputs(j, c) - (j > 0 ? inputs(j - 1, c) : 0.0);
          expected += change * model.at(row, c).StepResponse(t - j * sample_time);
        }
      }
      EXPECT_NEAR(plant.output()(row), expected, 1e-11) << "row " << row << " k " << k;
    }
  }
}

TEST(TransferFunctionPlantTest, BadInputIsReportedAndChangesNothing) {
  TransferFunctionPlant plant(WoodBerry(), 3.0);
  ASSERT_EQ(plant.Advance(Eigen::Vector2d(1.0, 0.0), Eigen::VectorXd::Zero(1)), AdvanceStatus::kOk);
  ASSERT_EQ(plant.Advance(Eigen::Vector2d(1.0, 0.0), Eigen::VectorXd::Zero(1)), AdvanceStatus::kOk);
  const Eigen::VectorXd before = plant.output();
  EXPECT_EQ(plant.Advance(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(1)),
            AdvanceStatus::kBadInputSize);
  EXPECT_EQ(plant.Advance(Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0.0),
                          Eigen::VectorXd::Zero(1)),
            AdvanceStatus::kNonFiniteInput);
  EXPECT_EQ(plant.output(), before);
  plant.Reset();
  EXPECT_TRUE(plant.output().isZero(0.0));
}

TEST(TransferFunctionPlantTest, RejectsBadConstruction) {
  EXPECT_THROW(TransferFunctionPlant(WoodBerry(), 0.0), std::invalid_argument);
  EXPECT_THROW(TransferFunctionMatrix(2, 2, 1, {{1.0, 1.0, 0.0}}), std::invalid_argument);
  EXPECT_THROW(TransferFunctionMatrix(1, 1, 0, {{1.0, -2.0, 0.0}}), std::invalid_argument);
  EXPECT_THROW(TransferFunctionMatrix(1, 1, 0, {{1.0, 2.0, -1.0}}), std::invalid_argument);
  EXPECT_THROW(
      TransferFunctionMatrix(1, 1, 0, {{std::numeric_limits<double>::quiet_NaN(), 2.0, 0.0}}),
      std::invalid_argument);
}

TEST(TransferFunctionPlantTest, AdvanceDoesNotAllocate) {
  if (!testing::MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  TransferFunctionPlant plant(WoodBerry(), 3.0);
  const Eigen::VectorXd u = Eigen::Vector2d(0.1, -0.2);
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.3);
  testing::MallocCounter counter;
  for (int k = 0; k < 50; ++k) ASSERT_EQ(plant.Advance(u, d), AdvanceStatus::kOk);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace neurodmc::plant
