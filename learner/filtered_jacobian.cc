#include "learner/filtered_jacobian.h"

#include "learner/demand.h"

namespace neurodmc::learner {

FilteredJacobian::FilteredJacobian(const Mlp& network,
                                   const std::vector<Eigen::MatrixXd>& network_effect)
    : effect_(network_effect), passes_(static_cast<int>(network_effect.size())) {
  Demand(passes_ >= 1, "the filtered update needs at least one A_j");
  error_rows_ = static_cast<int>(effect_.front().rows());
  for (const int size : network.layer_sizes()) {
    layer_outputs_.push_back(Eigen::MatrixXd::Zero(size, passes_));
    slopes_.push_back(Eigen::MatrixXd::Zero(size, passes_));
    if (layer_outputs_.size() > 1) {
      deltas_.push_back(Eigen::MatrixXd::Zero(size, Eigen::Index{error_rows_} * passes_));
    }
  }
}

void FilteredJacobian::Compute(const Mlp& network, RowMajorMatrix* phi) {
  const std::vector<Eigen::MatrixXd>& weights = network.weights();
  const std::vector<int>& sizes = network.layer_sizes();
  Demand(phi != nullptr && phi->rows() == error_rows_ && phi->cols() == network.num_weights(),
         "phi is E x num_weights");
  Demand(sizes.size() == layer_outputs_.size(), "the network has the shape given at construction");
  const bool bias = network.has_bias();
  const Eigen::Index m = passes_;

  // Eq. 1 for the m past inputs at once; F' = 1 − tanh² from the outputs.
  for (std::size_t l = 0; l < weights.size(); ++l) {
    Eigen::MatrixXd& out = layer_outputs_[l + 1];
    Demand(out.rows() == sizes[l + 1], "the network has the shape given at construction");
    out.noalias() = weights[l].leftCols(sizes[l]) * layer_outputs_[l];
    if (bias) out.colwise() += weights[l].col(sizes[l]);
    out = out.array().tanh().matrix();
    slopes_[l + 1] = (1.0 - out.array().square()).matrix();
  }

  // Eq. 3 with A_j's row r as the output vector: δ^L = A_j(r, :)ᵀ ⊙ F'(O^L(k−j)).
  Eigen::MatrixXd& output_deltas = deltas_.back();
  const Eigen::MatrixXd& output_slopes = slopes_.back();
  for (Eigen::Index r = 0; r < error_rows_; ++r) {
    for (Eigen::Index j = 0; j < m; ++j) {
      output_deltas.col(r * m + j) =
          effect_[static_cast<std::size_t>(j)].row(r).transpose().cwiseProduct(
              output_slopes.col(j));
    }
  }
  // Eq. 4 back through the hidden layers; deltas_[l] belongs to layer l + 1. The bias
  // column feeds no neuron, so it carries no error back.
  for (std::size_t l = weights.size() - 1; l > 0; --l) {
    deltas_[l - 1].noalias() = weights[l].leftCols(sizes[l]).transpose() * deltas_[l];
    for (Eigen::Index r = 0; r < error_rows_; ++r) {
      deltas_[l - 1].middleCols(r * m, m).array() *= slopes_[l].array();
    }
  }

  // Row r of Φ, matrix by matrix in column-major order: Σ_j δ(j, r) O(k−j)ᵀ, and Σ_j δ(j, r)
  // for the bias column.
  Eigen::Index offset = 0;
  for (std::size_t l = 0; l < weights.size(); ++l) {
    const Eigen::Index rows = weights[l].rows();
    for (Eigen::Index r = 0; r < error_rows_; ++r) {
      Eigen::Map<Eigen::MatrixXd> gradient(phi->row(r).data() + offset, rows, weights[l].cols());
      const auto deltas = deltas_[l].middleCols(r * m, m);
      gradient.leftCols(sizes[l]).noalias() = deltas * layer_outputs_[l].transpose();
      if (bias) gradient.col(sizes[l]) = deltas.rowwise().sum();
    }
    offset += weights[l].size();
  }
}

}  // namespace neurodmc::learner
