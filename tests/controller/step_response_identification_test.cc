#include "controller/step_response_identification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "controller/step_test_plan.h"
#include "plant/transfer_function_plant.h"
#include "tests/controller/step_test_simulation.h"
#include "tests/controller/wood_berry_fixture.h"
#include "tools/modeling/plant_step_response.h"

namespace neurodmc::controller {
namespace {

using modeling::SampleStepResponse;
using testing::SimulateStepTest;
using testing::SimulationSettings;

constexpr int kWoodBerryHorizon = 200;  // settled to 1e-10, as in tools/scenarios/wood_berry.yaml

StepTestPlan WoodBerryPlan(int hold, int repeats, int settle) {
  StepTestSettings settings;
  settings.base = Eigen::Vector2d(1.95, 1.71);  // lb/min, the plant file's steady state
  settings.step = Eigen::Vector2d(0.1, 0.1);
  settings.hold = hold;
  settings.repeats = repeats;
  settings.settle = settle;
  return StepTestPlan(settings);
}

SimulationSettings WoodBerryAtRest() {
  SimulationSettings settings;
  settings.output_base = Eigen::Vector2d(96.25, 0.5);  // mol%
  settings.disturbance_base = Eigen::VectorXd::Constant(1, 2.45);
  return settings;
}

double MaxAbs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

// The analytic truth is the exact sampling of the FOPDT elements (fractional dead times of
// 1, 7 and 8 min at T = 3 min included); the test sees only absolute u, d and y.
TEST(StepResponseIdentificationTest, WoodBerryMvColumnsAreExactWithoutNoise) {
  const plant::TransferFunctionMatrix tf = testing::WoodBerryPaper();
  plant::TransferFunctionPlant plant(tf, testing::kWoodBerrySampleTime);
  const StepTestPlan plan = WoodBerryPlan(kWoodBerryHorizon, 1, kWoodBerryHorizon);
  const StepTestRecord record = SimulateStepTest(plant, plan, WoodBerryAtRest());
  const IdentificationResult result = IdentifyStepResponse(record, {kWoodBerryHorizon, false});
  const StepResponseModel truth =
      SampleStepResponse(tf, testing::kWoodBerrySampleTime, kWoodBerryHorizon);

  EXPECT_EQ(result.model.sample_time, 3.0);
  EXPECT_EQ(result.model.horizon, kWoodBerryHorizon);
  ASSERT_EQ(result.model.num_outputs(), 2);
  ASSERT_EQ(result.model.num_disturbances(), 1);
  EXPECT_LT(MaxAbs(result.model.input_steps - truth.input_steps), 1e-7);
  EXPECT_NEAR(result.model.input_step(kWoodBerryHorizon)(0, 1), -18.9, 1e-6);  // a gain
  EXPECT_NEAR(result.model.input_step(2)(1, 0), 0.0, 1e-8);  // θ = 7 min: nothing at 6 min
  EXPECT_TRUE(result.model.disturbance_steps.isZero(0.0));   // d held: not identified
  EXPECT_FALSE(result.disturbance_regressed[0]);
  EXPECT_LT(result.residual_rms.maxCoeff(), 1e-9);
  EXPECT_NEAR(result.rest_output(0), 96.25, 1e-9);
  EXPECT_NEAR(result.rest_output(1), 0.5, 1e-9);
  EXPECT_EQ(result.rows, plan.total_samples() - kWoodBerryHorizon);
  EXPECT_EQ(result.parameters, 2 * kWoodBerryHorizon + 1);
}

// Steps shorter than the horizon repeat with a period below it: lags a period apart cannot
// be told apart, and the fit says so instead of returning a model.
TEST(StepResponseIdentificationTest, HoldsShorterThanTheHorizonAreRefused) {
  plant::TransferFunctionPlant plant(testing::WoodBerryPaper(), testing::kWoodBerrySampleTime);
  const StepTestRecord record = SimulateStepTest(plant, WoodBerryPlan(50, 4, 0), WoodBerryAtRest());
  try {
    (void)IdentifyStepResponse(record, {kWoodBerryHorizon, false});
    FAIL() << "a periodic record of period 100 < 200 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hold each step for at least the horizon"),
              std::string::npos)
        << e.what();
  }
}

TEST(StepResponseIdentificationTest, MovingObservedDisturbanceIsIdentifiedWithTheMvs) {
  const plant::TransferFunctionMatrix tf = testing::WoodBerryPaper();
  plant::TransferFunctionPlant plant(tf, testing::kWoodBerrySampleTime);
  const StepTestPlan plan = WoodBerryPlan(kWoodBerryHorizon, 1, kWoodBerryHorizon);
  SimulationSettings settings = WoodBerryAtRest();
  // The feed of the training pattern: random levels within ±0.5 lb/min, every 30 samples.
  settings.disturbance_path =
      testing::RandomSteps(plan.total_samples(), settings.disturbance_base, 0.5, 30, 7);
  const StepTestRecord record = SimulateStepTest(plant, plan, settings);
  const StepResponseModel truth =
      SampleStepResponse(tf, testing::kWoodBerrySampleTime, kWoodBerryHorizon);

  const IdentificationResult identified = IdentifyStepResponse(record, {kWoodBerryHorizon, true});
  EXPECT_TRUE(identified.disturbance_regressed[0]);
  EXPECT_LT(MaxAbs(identified.model.input_steps - truth.input_steps), 1e-6);
  EXPECT_LT(MaxAbs(identified.model.disturbance_steps - truth.disturbance_steps), 1e-6);
  EXPECT_NEAR(identified.model.disturbance_step(kWoodBerryHorizon)(1, 0), 4.9, 1e-6);

  // Not asked for: the columns stay zero, but the disturbance is still a regressor, so the
  // MV columns are as good.
  const IdentificationResult mv_only = IdentifyStepResponse(record, {kWoodBerryHorizon, false});
  EXPECT_TRUE(mv_only.model.disturbance_steps.isZero(0.0));
  EXPECT_LT(MaxAbs(mv_only.model.input_steps - truth.input_steps), 1e-6);

  // Why: the same record with the disturbance hidden biases the MV columns badly.
  StepTestRecord hidden = record;
  hidden.disturbances.resize(hidden.outputs.rows(), 0);
  const IdentificationResult biased = IdentifyStepResponse(hidden, {kWoodBerryHorizon, false});
  EXPECT_GT(MaxAbs(biased.model.input_steps - truth.input_steps), 1.0);
  EXPECT_GT(biased.residual_rms.minCoeff(), 0.1);
}

// A SISO FOPDT (K = 2, τ = 5, θ = 2.5: a fractional dead time at T = 1) settles to 2e-7
// within 80 samples; small enough to repeat the test many times.
constexpr int kSisoHorizon = 80;
plant::TransferFunctionMatrix Siso() {
  return plant::TransferFunctionMatrix(1, 1, 0, {{2.0, 5.0, 2.5}});
}

StepTestPlan SisoPlan(int repeats, bool both_directions) {
  StepTestSettings settings;
  settings.base = Eigen::VectorXd::Constant(1, 10.0);
  settings.step = Eigen::VectorXd::Constant(1, 1.0);
  settings.hold = kSisoHorizon;
  settings.repeats = repeats;
  settings.settle = kSisoHorizon;
  settings.both_directions = both_directions;
  return StepTestPlan(settings);
}

struct NoisyFit {
  double rms_error = 0.0;
  double rms_z = 0.0;  // RMS of error / stated standard error: ≈ 1 if the statement is right
};

NoisyFit FitWithNoise(int repeats, std::uint64_t seed, double sigma, double smoothing = 0.0) {
  plant::TransferFunctionPlant plant(Siso(), 1.0);
  SimulationSettings settings;
  settings.output_base = Eigen::VectorXd::Constant(1, 50.0);
  settings.noise_sigma = sigma;
  settings.seed = seed;
  const StepTestRecord record = SimulateStepTest(plant, SisoPlan(repeats, false), settings);
  const IdentificationResult result =
      IdentifyStepResponse(record, {kSisoHorizon, false, smoothing});
  const Eigen::MatrixXd error =
      result.model.input_steps - SampleStepResponse(Siso(), 1.0, kSisoHorizon).input_steps;
  NoisyFit fit;
  fit.rms_error = std::sqrt(error.squaredNorm() / static_cast<double>(error.size()));
  const Eigen::ArrayXXd z = error.array() / result.standard_error.array();
  fit.rms_z = std::sqrt(z.square().mean());
  EXPECT_NEAR(result.noise_sigma(0), sigma, 0.25 * sigma);  // the noise is what is left
  EXPECT_LT(result.residual_rms(0), result.noise_sigma(0));
  return fit;
}

TEST(StepResponseIdentificationTest, NoiseErrorShrinksWithRepeatsAsStated) {
  const double sigma = 0.05;  // 2.5 % of the gain
  double one = 0.0, four = 0.0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const NoisyFit single = FitWithNoise(1, seed, sigma);
    const NoisyFit repeated = FitWithNoise(4, seed + 100, sigma);
    one += single.rms_error / 3.0;
    four += repeated.rms_error / 3.0;
    // The stated standard errors describe the actual errors.
    EXPECT_GT(single.rms_z, 0.6);
    EXPECT_LT(single.rms_z, 1.6);
    EXPECT_GT(repeated.rms_z, 0.6);
    EXPECT_LT(repeated.rms_z, 1.6);
  }
  std::printf("RMS coefficient error, mean of 3 seeds: %.4g (1 repeat), %.4g (4 repeats)\n", one,
              four);
  // Four times the data: about half the error (1/√4).
  EXPECT_LT(four, 0.7 * one) << "1 repeat " << one << ", 4 repeats " << four;
  EXPECT_GT(four, 0.3 * one);
}

TEST(StepResponseIdentificationTest, CrossValidatedSmoothingKeepsNoiseFreeDataExact) {
  const plant::TransferFunctionMatrix tf = testing::WoodBerryPaper();
  plant::TransferFunctionPlant plant(tf, testing::kWoodBerrySampleTime);
  const StepTestRecord record = SimulateStepTest(
      plant, WoodBerryPlan(kWoodBerryHorizon, 1, kWoodBerryHorizon), WoodBerryAtRest());
  const IdentificationResult result =
      IdentifyStepResponse(record, {kWoodBerryHorizon, false, -1.0});
  EXPECT_TRUE(result.smoothing.isZero(0.0));
  const StepResponseModel truth =
      SampleStepResponse(tf, testing::kWoodBerrySampleTime, kWoodBerryHorizon);
  EXPECT_LT(MaxAbs(result.model.input_steps - truth.input_steps), 1e-7);
}

TEST(StepResponseIdentificationTest, SmoothingLowersTheRmsNoiseError) {
  double plain = 0.0, smoothed = 0.0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    plain += FitWithNoise(1, seed, 0.05, 0.0).rms_error;
    smoothed += FitWithNoise(1, seed, 0.05, -1.0).rms_error;
  }
  std::printf("RMS coefficient error, sum of 3 seeds: %.4g plain, %.4g smoothed\n", plain,
              smoothed);
  EXPECT_LT(smoothed, 0.9 * plain);
}

// y = L + a·L², L an FOPDT: a stand-in for an even-order nonlinearity.
class QuadraticOutputPlant final : public plant::Plant {
 public:
  explicit QuadraticOutputPlant(double a) : linear_(Siso(), 1.0), a_(a), output_(1) { Reset(); }
  int num_outputs() const override { return 1; }
  int num_inputs() const override { return 1; }
  int num_disturbances() const override { return 0; }
  double sample_time() const override { return 1.0; }
  [[nodiscard]] plant::AdvanceStatus Advance(const Eigen::Ref<const Eigen::VectorXd>& u,
                                             const Eigen::Ref<const Eigen::VectorXd>& d) override {
    const plant::AdvanceStatus status = linear_.Advance(u, d);
    const double l = linear_.output()(0);
    output_(0) = l + a_ * l * l;
    return status;
  }
  const Eigen::VectorXd& output() const override { return output_; }
  void Reset() override {
    linear_.Reset();
    output_.setZero();
  }

 private:
  plant::TransferFunctionPlant linear_;
  double a_;
  Eigen::VectorXd output_;
};

TEST(StepResponseIdentificationTest, BothDirectionsCancelAnEvenOrderNonlinearity) {
  SimulationSettings settings;
  settings.output_base = Eigen::VectorXd::Constant(1, 0.0);
  settings.disturbance_base = Eigen::VectorXd(0);
  const StepResponseModel linear = SampleStepResponse(Siso(), 1.0, kSisoHorizon);
  QuadraticOutputPlant plant(0.1);
  // Plain least squares: the point is what the fit of the data does, not the smoothing.
  const auto up_only = IdentifyStepResponse(SimulateStepTest(plant, SisoPlan(1, false), settings),
                                            {kSisoHorizon, false, 0.0});
  const auto both = IdentifyStepResponse(SimulateStepTest(plant, SisoPlan(1, true), settings),
                                         {kSisoHorizon, false, 0.0});
  // Up only: the gain is that of the chord, K + a·K²·h = 2.4.
  EXPECT_NEAR(up_only.model.input_step(kSisoHorizon)(0, 0), 2.4, 1e-5);
  // Up and down: the linear part exactly (the quadratic part is orthogonal to the regressors).
  EXPECT_LT(MaxAbs(both.model.input_steps - linear.input_steps), 1e-6);
}

TEST(StepResponseIdentificationTest, RefusesWhatTheRecordCannotDetermine) {
  plant::TransferFunctionPlant plant(testing::WoodBerryPaper(), testing::kWoodBerrySampleTime);
  const StepTestRecord record = SimulateStepTest(
      plant, WoodBerryPlan(kWoodBerryHorizon, 1, kWoodBerryHorizon), WoodBerryAtRest());
  auto message = [](const StepTestRecord& r, IdentificationSettings s) {
    try {
      (void)IdentifyStepResponse(r, s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(record, {kWoodBerryHorizon, true}).find("d1 never moved"), std::string::npos);
  EXPECT_NE(message(record, {600, false}).find("record longer"), std::string::npos);
  EXPECT_NE(message(record, {0, false}).find("horizon"), std::string::npos);

  StepTestRecord no_second_step = record;
  no_second_step.inputs.col(1).setConstant(1.71);
  EXPECT_NE(message(no_second_step, {kWoodBerryHorizon, false}).find("u2 did not move"),
            std::string::npos)
      << message(no_second_step, {kWoodBerryHorizon, false});

  StepTestRecord short_inputs = record;
  short_inputs.inputs.conservativeResize(10, Eigen::NoChange);
  EXPECT_NE(message(short_inputs, {kWoodBerryHorizon, false}).find("MV"), std::string::npos);

  StepTestRecord not_finite = record;
  not_finite.outputs(5, 0) = std::nan("");
  EXPECT_NE(message(not_finite, {kWoodBerryHorizon, false}).find("non-finite"), std::string::npos);
}

}  // namespace
}  // namespace neurodmc::controller
