#pragma once

#include <string>

#include <Eigen/Core>

#include "plant/plant.h"
#include "plant/transfer_function_matrix.h"

namespace neurodmc::controller {

/// A truncated step-response model: S_i, the response of every output at sample i to a
/// unit step held from sample 0, for i = 1..horizon. Beyond the horizon the response is
/// taken as settled (S_i = S_horizon), so the horizon must cover the slowest settling.
struct StepResponseModel {
  double sample_time = 0.0;
  int horizon = 0;
  /// (horizon · ny) × nu; rows i·ny .. i·ny+ny−1 hold S_{i+1} for the MVs.
  Eigen::MatrixXd input_steps;
  /// (horizon · ny) × nd; the same for the measured disturbances (may have 0 columns).
  Eigen::MatrixXd disturbance_steps;

  int num_outputs() const { return horizon > 0 ? static_cast<int>(input_steps.rows()) / horizon : 0; }
  int num_inputs() const { return static_cast<int>(input_steps.cols()); }
  int num_disturbances() const { return static_cast<int>(disturbance_steps.cols()); }
  /// S_i for the MVs, 1 ≤ i ≤ horizon (ny × nu).
  auto input_step(int i) const { return input_steps.middleRows((i - 1) * num_outputs(), num_outputs()); }
  auto disturbance_step(int i) const {
    return disturbance_steps.middleRows((i - 1) * num_outputs(), num_outputs());
  }

  /// Largest |S_horizon − S_{horizon−1}| over all elements: how far from settled the
  /// truncation is.
  double TruncationResidual() const;

  /// @throws std::invalid_argument on inconsistent sizes, a non-positive sample time or
  /// horizon, or a non-finite coefficient.
  void Validate() const;
};

/// Samples the analytic step responses of a transfer-function matrix, which a
/// zero-order hold makes exact at the samples.
/// @throws std::invalid_argument on a sample time ≤ 0 or a horizon < 1.
StepResponseModel SampleStepResponse(const plant::TransferFunctionMatrix& model,
                                     double sample_time, int horizon);

/// Measures the step responses by perturbing a plant around its steady state: for each MV
/// and each disturbance in turn, Reset(), hold a step of size `step` (the same for every
/// column, in that column's units) for `horizon` samples, and divide the response by it.
/// The plant is Reset() afterwards.
/// @throws std::runtime_error when the plant fails to advance.
StepResponseModel MeasureStepResponse(plant::Plant& plant, int horizon,
                                      const Eigen::VectorXd& step);

/// CSV with a header `time,y1:u1,y1:u2,..,y1:d1,..,y2:u1,..` (output-major, MVs before
/// disturbances, 1-based) and one row per sample time T, 2T, … The sample time is read
/// from the time column, which must rise evenly.
/// @throws std::runtime_error naming the file, the line and the reason.
StepResponseModel ReadStepResponseCsv(const std::string& path);
void WriteStepResponseCsv(const StepResponseModel& model, const std::string& path);

}  // namespace neurodmc::controller
