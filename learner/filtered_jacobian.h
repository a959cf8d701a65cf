#pragma once

#include <Eigen/Core>
#include <vector>

#include "learner/mlp.h"

namespace neurodmc::learner {

/// Φ = Σ_j A_j ∂O(k−j)/∂W, the Jacobian of the filtered update (learner/LEARNING.md), for
/// all m past samples at once: each layer's m forward passes are one matrix product, and for
/// each row r of the A_j, the m back-propagations of A_j(r, :) are another and row r of Φ a
/// third. A few small GEMMs, where one pass per sample and one back-propagation per row of
/// each A_j were m·E tiny vector operations (most of the learner's time). Φ equals that sum
/// of Mlp::AddOutputGradient() rows up to rounding.
class FilteredJacobian {
 public:
  using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  /// For @p passes = m past samples and an error of @p error_rows = E rows.
  FilteredJacobian(const Mlp& network, int passes, int error_rows);

  /// Column j − 1 of this matrix is to hold the input that made U_n(k−j), j = 1 … m.
  Eigen::MatrixXd& past_inputs() { return layer_outputs_.front(); }

  /// Φ (E × num_weights, the weights in Mlp::OutputJacobian()'s order) at today's weights
  /// of @p network, which must have the shape given at construction. @p network_effect:
  /// A_1 … A_m, each E × num_outputs (the caller checks their values; the learner owns
  /// them). Real-time safe.
  void Compute(const Mlp& network, const std::vector<Eigen::MatrixXd>& network_effect,
               RowMajorMatrix* phi);

 private:
  int passes_ = 0, error_rows_ = 0;
  // Layer l's outputs for the m passes, one column each (layer 0: the inputs).
  std::vector<Eigen::MatrixXd> layer_outputs_;
  // δ of layer l + 1 (Eqs. 3-4) for one row r of the A_j: column j − 1 for A_j(r, :).
  std::vector<Eigen::MatrixXd> deltas_;
};

}  // namespace neurodmc::learner
