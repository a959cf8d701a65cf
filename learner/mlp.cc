#include "learner/mlp.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/random.h"
#include "learner/demand.h"

namespace neurodmc::learner {

Mlp::Mlp(std::vector<int> layer_sizes, bool bias)
    : layer_sizes_(std::move(layer_sizes)), bias_(bias) {
  if (layer_sizes_.size() < 2) {
    throw std::invalid_argument("Mlp: layer_sizes must have at least 2 entries, got " +
                                std::to_string(layer_sizes_.size()));
  }
  for (std::size_t l = 0; l < layer_sizes_.size(); ++l) {
    if (layer_sizes_[l] < 1) {
      throw std::invalid_argument("Mlp: layer_sizes[" + std::to_string(l) +
                                  "] must be at least 1, got " + std::to_string(layer_sizes_[l]));
    }
  }
  const int extra = bias_ ? 1 : 0;
  weights_.reserve(layer_sizes_.size() - 1);
  for (std::size_t l = 0; l + 1 < layer_sizes_.size(); ++l) {
    weights_.push_back(Eigen::MatrixXd::Zero(layer_sizes_[l + 1], layer_sizes_[l] + extra));
  }
}

void Mlp::InitializeRandom(std::uint64_t seed, double scale) {
  if (!std::isfinite(scale) || scale < 0.0) {
    throw std::invalid_argument("Mlp::InitializeRandom: scale must be finite and >= 0, got " +
                                std::to_string(scale));
  }
  Rng rng(seed);
  // Layer by layer, each matrix in storage (column-major) order, so a seed fixes every weight.
  for (Eigen::MatrixXd& w : weights_) {
    for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = UniformReal(rng, -scale, scale);
  }
}

ForwardPass Mlp::MakeForwardPass() const {
  ForwardPass pass;
  pass.layer_outputs.reserve(layer_sizes_.size());
  for (int size : layer_sizes_) pass.layer_outputs.push_back(Eigen::VectorXd::Zero(size));
  return pass;
}

BackpropWorkspace Mlp::MakeWorkspace() const {
  BackpropWorkspace workspace;
  workspace.deltas.reserve(layer_sizes_.size() - 1);
  for (std::size_t l = 1; l < layer_sizes_.size(); ++l) {
    workspace.deltas.push_back(Eigen::VectorXd::Zero(layer_sizes_[l]));
  }
  workspace.unit_error = Eigen::VectorXd::Zero(layer_sizes_.back());
  return workspace;
}

void Mlp::Forward(const Eigen::Ref<const Eigen::VectorXd>& input, ForwardPass* pass) const {
  Demand(pass != nullptr, "pass != nullptr");
  std::vector<Eigen::VectorXd>& outputs = pass->layer_outputs;
  Demand(outputs.size() == layer_sizes_.size(), "pass has one output per layer");
  Demand(input.size() == layer_sizes_.front(), "input.size() == num_inputs()");
  outputs.front() = input;  // O^1 is the input itself.
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    const Eigen::MatrixXd& w = weights_[l];
    const Eigen::VectorXd& in = outputs[l];
    Eigen::VectorXd& out = outputs[l + 1];
    Demand(in.size() == layer_sizes_[l] && out.size() == layer_sizes_[l + 1],
           "pass came from MakeForwardPass()");
    const Eigen::Index n_in = in.size();
    out.noalias() = w.leftCols(n_in) * in;  // Eq. 1: Σ_i W_ij O_i^{l-1}
    if (bias_) out += w.col(n_in);          // the bias weight times a constant input of 1
    out = out.array().tanh().matrix();      // F = tanh
  }
}

void Mlp::ComputeDeltas(const ForwardPass& pass,
                        const Eigen::Ref<const Eigen::VectorXd>& output_error,
                        BackpropWorkspace* workspace) const {
  Demand(workspace != nullptr, "workspace != nullptr");
  const std::vector<Eigen::VectorXd>& outputs = pass.layer_outputs;
  std::vector<Eigen::VectorXd>& deltas = workspace->deltas;
  const std::size_t num_matrices = weights_.size();
  Demand(outputs.size() == layer_sizes_.size(), "pass has one output per layer");
  Demand(deltas.size() == num_matrices, "workspace came from MakeWorkspace()");
  Demand(output_error.size() == layer_sizes_.back(), "output_error.size() == num_outputs()");
  for (std::size_t l = 0; l < layer_sizes_.size(); ++l) {
    Demand(outputs[l].size() == layer_sizes_[l], "pass came from MakeForwardPass()");
    if (l > 0) Demand(deltas[l - 1].size() == layer_sizes_[l], "workspace from MakeWorkspace()");
  }

  // tanh'(x) = 1 − tanh(x)², so F' comes from the stored outputs of the pass.
  // Eq. 3: δ^L = (T − O^L) F'.
  deltas.back() = output_error.cwiseProduct((1.0 - outputs.back().array().square()).matrix());
  // Eq. 4, from the output backwards; every δ uses the weights from before any update.
  for (std::size_t m = num_matrices - 1; m > 0; --m) {
    const Eigen::Index n_hidden = layer_sizes_[m];
    // The bias column feeds no neuron of layer m, so it carries no error back.
    deltas[m - 1].noalias() = weights_[m].leftCols(n_hidden).transpose() * deltas[m];
    deltas[m - 1].array() *= 1.0 - outputs[m].array().square();
  }
}

void Mlp::Backpropagate(const ForwardPass& pass,
                        const Eigen::Ref<const Eigen::VectorXd>& output_error, double learning_rate,
                        BackpropWorkspace* workspace) {
  ComputeDeltas(pass, output_error, workspace);
  const std::vector<Eigen::VectorXd>& outputs = pass.layer_outputs;
  const std::vector<Eigen::VectorXd>& deltas = workspace->deltas;
  // Eqs. 2-4: W += η ΔW with ΔW = δ^l O^{l-1}ᵀ (and δ^l times 1 for the bias column).
  for (std::size_t m = 0; m < weights_.size(); ++m) {
    const Eigen::Index n_in = layer_sizes_[m];
    weights_[m].leftCols(n_in).noalias() += (learning_rate * deltas[m]) * outputs[m].transpose();
    if (bias_) weights_[m].col(n_in) += learning_rate * deltas[m];
  }
}

void Mlp::OutputJacobian(const ForwardPass& pass, BackpropWorkspace* workspace,
                         Eigen::Ref<Eigen::MatrixXd> jacobian) const {
  const int num_outputs = layer_sizes_.back();
  Demand(workspace != nullptr && workspace->unit_error.size() == num_outputs,
         "workspace came from MakeWorkspace()");
  Demand(jacobian.rows() == num_outputs && jacobian.cols() == num_weights(),
         "jacobian is num_outputs x num_weights");
  jacobian.setZero();
  for (int j = 0; j < num_outputs; ++j) {
    workspace->unit_error.setZero();
    workspace->unit_error[j] = 1.0;
    AddOutputGradient(pass, workspace->unit_error, workspace, jacobian.row(j));
  }
}

void Mlp::AddOutputGradient(const ForwardPass& pass, const Eigen::Ref<const Eigen::VectorXd>& v,
                            BackpropWorkspace* workspace,
                            Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row) const {
  Demand(workspace != nullptr && v.size() == layer_sizes_.back(),
         "workspace came from MakeWorkspace() and v has one entry per output");
  Demand(row.size() == num_weights(), "row has one entry per weight");
  ComputeDeltas(pass, v, workspace);
  const std::vector<Eigen::VectorXd>& outputs = pass.layer_outputs;
  Eigen::Index offset = 0;
  for (std::size_t m = 0; m < weights_.size(); ++m) {
    const Eigen::VectorXd& delta = workspace->deltas[m];
    const Eigen::Index rows = weights_[m].rows();
    const Eigen::Index n_in = layer_sizes_[m];
    // Column c of matrix m holds ∂(vᵀO)/∂W(r, c) = δ_r · o_c (1 for the bias column).
    for (Eigen::Index c = 0; c < n_in; ++c) {
      row.segment(offset + c * rows, rows) += (outputs[m][c] * delta).transpose();
    }
    if (bias_) row.segment(offset + n_in * rows, rows) += delta.transpose();
    offset += weights_[m].size();
  }
}

void Mlp::AddToWeights(const Eigen::Ref<const Eigen::VectorXd>& step, double step_size) {
  Demand(step.size() == num_weights(), "step has one entry per weight");
  Eigen::Index offset = 0;
  for (Eigen::MatrixXd& w : weights_) {
    Eigen::Map<Eigen::VectorXd>(w.data(), w.size()) += step_size * step.segment(offset, w.size());
    offset += w.size();
  }
}

int Mlp::num_weights() const {
  Eigen::Index total = 0;
  for (const Eigen::MatrixXd& w : weights_) total += w.size();
  return static_cast<int>(total);
}

}  // namespace neurodmc::learner
