#pragma once

#include <Eigen/Core>

namespace neurodmc::learner {

/// The learner's scales, from the plant's steady-state gains and the disturbance range
/// (learner/LEARNING.md, "Scales from the model").
struct FeedforwardScales {
  /// F = −G(0)⁺·G_d(0) (nu × nd): the steady-state feedforward per unit of each disturbance
  /// (the least-squares, least-norm one when G(0) is singular or not square).
  Eigen::MatrixXd feedforward_gain;
  /// Σ_l |F_jl|·range_l: the largest steady-state feedforward of MV j over the range.
  Eigen::VectorXd largest_feedforward;
  Eigen::VectorXd output_scale;       ///< margin · largest_feedforward, floored (> 0)
  Eigen::VectorXd disturbance_scale;  ///< the range: the inputs are D / range, within ±1
  int rank = 0;                       ///< numerical rank of G(0)
  double condition = 0.0;             ///< σ_max / σ_min of G(0) (∞ when singular)
};

/// The margin leaves the tanh room above the steady-state feedforward (|O| ≤ 1/margin
/// there) for the transient, which can exceed it. An MV that no disturbance needs gets
/// floor_fraction of the largest MV's scale, so that every scale is > 0.
/// @throws std::invalid_argument on sizes that do not fit, a range ≤ 0, or a G_d(0) that
/// moves no CV (no feedforward to learn).
FeedforwardScales ScalesFromSteadyState(const Eigen::MatrixXd& input_gain,
                                        const Eigen::MatrixXd& disturbance_gain,
                                        const Eigen::VectorXd& disturbance_range,
                                        double margin = 2.0, double floor_fraction = 0.05);

}  // namespace neurodmc::learner
