#pragma once

#include <Eigen/Core>
#include <string>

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

  int num_outputs() const {
    return horizon > 0 ? static_cast<int>(input_steps.rows()) / horizon : 0;
  }
  int num_inputs() const { return static_cast<int>(input_steps.cols()); }
  int num_disturbances() const { return static_cast<int>(disturbance_steps.cols()); }
  /// S_i for the MVs, 1 ≤ i ≤ horizon (ny × nu).
  auto input_step(int i) const {
    return input_steps.middleRows((i - 1) * num_outputs(), num_outputs());
  }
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

/// CSV with a header `time,y1:u1,y1:u2,..,y1:d1,..,y2:u1,..` (output-major, MVs before
/// disturbances, 1-based) and one row per sample time T, 2T, … The sample time is read
/// from the time column, which must rise evenly.
/// @throws std::runtime_error naming the file, the line and the reason.
StepResponseModel ReadStepResponseCsv(const std::string& path);
void WriteStepResponseCsv(const StepResponseModel& model, const std::string& path);

}  // namespace neurodmc::controller
