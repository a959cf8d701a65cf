#include "learner/filtered_jacobian.h"

#include "learner/demand.h"

namespace neurodmc::learner {

FilteredJacobian::FilteredJacobian(const Mlp& network, int passes, int error_rows)
    : passes_(passes), error_rows_(error_rows) {
  Demand(passes_ >= 1, "the filtered update needs at least one A_j");
  Demand(error_rows_ >= 1, "the filtered update's error has at least one row");
  for (const int size : network.layer_sizes()) {
    layer_outputs_.push_back(Eigen::MatrixXd::Zero(size, passes_));
    if (layer_outputs_.size() > 1) deltas_.push_back(Eigen::MatrixXd::Zero(size, passes_));
  }
}

void FilteredJacobian::Compute(const Mlp& network,
                               const std::vector<Eigen::MatrixXd>& network_effect,
                               RowMajorMatrix* phi) {
  const std::vector<Eigen::MatrixXd>& weights = network.weights();
  const std::vector<int>& sizes = network.layer_sizes();
  Demand(phi != nullptr && phi->rows() == error_rows_ && phi->cols() == network.num_weights(),
         "phi is E x num_weights");
  Demand(sizes.size() == layer_outputs_.size(), "the network has the shape given at construction");
  Demand(network_effect.size() == static_cast<std::size_t>(passes_),
         "one A_j per pass given at construction");
  for (const Eigen::MatrixXd& a : network_effect) {
    Demand(a.rows() == error_rows_ && a.cols() == sizes.back(), "each A_j is E x num_outputs");
  }
  const bool bias = network.has_bias();

  // Eq. 1 for the m past inputs at once.
  for (std::size_t l = 0; l < weights.size(); ++l) {
    Eigen::MatrixXd& out = layer_outputs_[l + 1];
    Demand(out.rows() == sizes[l + 1], "the network has the shape given at construction");
    out.noalias() = weights[l].leftCols(sizes[l]) * layer_outputs_[l];
    if (bias) out.colwise() += weights[l].col(sizes[l]);
    out = out.array().tanh().matrix();
  }

  for (Eigen::Index r = 0; r < error_rows_; ++r) {
    // Eq. 3 with row r of A_j as the output vector: δ^L = A_j(r, :)ᵀ ⊙ F'(O^L(k−j)), where
    // tanh' = 1 − tanh² comes from the outputs.
    Eigen::MatrixXd& output_deltas = deltas_.back();
    for (Eigen::Index j = 0; j < passes_; ++j) {
      output_deltas.col(j) = network_effect[static_cast<std::size_t>(j)].row(r).transpose();
    }
    output_deltas.array() *= 1.0 - layer_outputs_.back().array().square();
    // Eq. 4 back through the hidden layers; deltas_[l] belongs to layer l + 1. The bias
    // column feeds no neuron, so it carries no error back.
    for (std::size_t l = weights.size() - 1; l > 0; --l) {
      deltas_[l - 1].noalias() = weights[l].leftCols(sizes[l]).transpose() * deltas_[l];
      deltas_[l - 1].array() *= 1.0 - layer_outputs_[l].array().square();
    }
    // Row r of Φ, matrix by matrix in column-major order: Σ_j δ(j) O(k−j)ᵀ, and Σ_j δ(j)
    // for the bias column.
    Eigen::Index offset = 0;
    for (std::size_t l = 0; l < weights.size(); ++l) {
      Eigen::Map<Eigen::MatrixXd> gradient(phi->row(r).data() + offset, weights[l].rows(),
                                           weights[l].cols());
      gradient.leftCols(sizes[l]).noalias() = deltas_[l] * layer_outputs_[l].transpose();
      if (bias) gradient.col(sizes[l]) = deltas_[l].rowwise().sum();
      offset += weights[l].size();
    }
  }
}

}  // namespace neurodmc::learner
