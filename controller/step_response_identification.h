#pragma once

#include <Eigen/Core>
#include <vector>

#include "controller/step_response_model.h"

namespace neurodmc::controller {

/// What a step test recorded, one row per sample k, in absolute engineering values.
struct StepTestRecord {
  double sample_time = 0.0;
  Eigen::MatrixXd inputs;        ///< K × nu: u(k), held over [k, k+1)
  Eigen::MatrixXd disturbances;  ///< K × nd: d(k), held over [k, k+1) (may have 0 columns)
  Eigen::MatrixXd outputs;       ///< K × ny: y(k), sampled at k, before u(k) acts
};

struct IdentificationSettings {
  int horizon = 0;  ///< step-response coefficients per element (N)
  /// Write the disturbance columns from the observed disturbance. Either way a disturbance
  /// that moved during the test is a regressor, so that its effect does not bias the MV
  /// columns; without this its columns are written as zero (no feedforward model).
  bool identify_disturbances = false;
  /// Weight of the penalty on the curvature of the step responses, relative to the data
  /// (1 balances them): < 0 chooses it per output by generalised cross-validation from
  /// {0, 1e-6 … 1}, which keeps 0 (plain least squares) for noise-free data; 0 turns it off.
  /// Off by default: it lowers the RMS error under noise, but biases the coefficients at
  /// a dead-time kink, and the first coefficients are the ones a DMC is most sensitive to.
  double smoothing = 0.0;
};

/// The identified model and how well the record determined it.
struct IdentificationResult {
  StepResponseModel model;
  std::vector<bool> disturbance_regressed;  ///< per disturbance: it moved, so it was fitted
  int rows = 0;        ///< samples fitted (K − N: each needs N samples of history)
  int parameters = 0;  ///< coefficients per output, the constant included
  /// The fitted constant: the outputs, settled, with every input at its first recorded value.
  Eigen::VectorXd rest_output;
  Eigen::VectorXd residual_rms;  ///< per output, in the output's units
  /// σ̂ = √(RSS / (rows − tr H)) per output: the measurement noise's estimated std (the
  /// residual RMS understates it by the effective number of fitted parameters, tr H).
  Eigen::VectorXd noise_sigma;
  Eigen::VectorXd smoothing;  ///< the relative penalty weight used, per output
  /// σ̂·√diag(M⁻¹AᵀAM⁻¹), M = AᵀA + λLᵀL, of every coefficient, laid out as
  /// [input_steps disturbance_steps]; zero for the columns not written. Under white
  /// measurement noise, the standard deviation of each coefficient's error (without
  /// smoothing; with it, the spread only, not the smoothing's bias).
  Eigen::MatrixXd standard_error;
};

/// Least squares (optionally penalised, see IdentificationSettings::smoothing) on the
/// truncated step-response form of every output (DMC's model):
///   y(k) = c + Σ_{i=1}^{N−1} S_i Δv(k−i) + S_N (v(k−N) − v(0)),
/// v = the MVs and the moving disturbances. Rows are k = N … K−1, so every regressor comes
/// from the record and nothing is assumed about the plant before it (only that it settles
/// within N samples). Repeated steps are averaged by the fit; white noise on y leaves the
/// estimate unbiased, its spread shrinking as 1/√repeats. Solved by column-pivoting
/// Householder QR on unit-norm columns.
/// @throws std::invalid_argument on sizes that differ, a horizon < 1, a non-finite value,
/// too few rows for the coefficients, a record that does not determine every coefficient
/// (a column never moved, or steps too short or too few), or identify_disturbances with a
/// disturbance that never moved. The message says which.
IdentificationResult IdentifyStepResponse(const StepTestRecord& record,
                                          const IdentificationSettings& settings);

}  // namespace neurodmc::controller
