#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace neurodmc::learner {

/// Everything one forward pass leaves behind: the output of every layer (Eq. 1).
/// Disturbance error learning back-propagates through the pass that produced
/// U_n(k-1), so a pass is a value that can be kept.
struct ForwardPass {
  /// layer_outputs[0] is the input O^1; layer_outputs[L-1] is the output O^L.
  std::vector<Eigen::VectorXd> layer_outputs;
};

/// Scratch space for back-propagation, allocated once.
struct BackpropWorkspace {
  std::vector<Eigen::VectorXd> deltas;  ///< δ^l of Eqs. 3-4, one per non-input layer.
  Eigen::VectorXd unit_error;           ///< one per output, for OutputJacobian()
};

/// A multilayer feedforward network with tanh activations on every non-input layer
/// (Eqs. 1-4). Without bias (the default) it follows Eq. 1 exactly; with bias each
/// neuron also gets a weight on a constant input of 1.
class Mlp {
 public:
  /// @throws std::invalid_argument with fewer than two layers or a size below 1.
  explicit Mlp(std::vector<int> layer_sizes, bool bias = false);

  /// Draws every weight uniformly from [-scale, scale] with a seeded generator
  /// whose output is the same on every platform.
  void InitializeRandom(std::uint64_t seed, double scale);

  ForwardPass MakeForwardPass() const;
  BackpropWorkspace MakeWorkspace() const;

  /// Eq. 1. Real-time safe when `pass` came from MakeForwardPass().
  void Forward(const Eigen::Ref<const Eigen::VectorXd>& input, ForwardPass* pass) const;

  /// Eqs. 2-4: back-propagates output_error = T − O^L through `pass` (the pass that
  /// produced O^L) and adds learning_rate · ΔW to every weight. All deltas use the
  /// weights from before the update. Real-time safe.
  void Backpropagate(const ForwardPass& pass, const Eigen::Ref<const Eigen::VectorXd>& output_error,
                     double learning_rate, BackpropWorkspace* workspace);

  /// ∂O^L/∂W at `pass`: one row per output, one column per weight, the weights in
  /// storage order (matrix by matrix, each column-major). Real-time safe.
  void OutputJacobian(const ForwardPass& pass, BackpropWorkspace* workspace,
                      Eigen::Ref<Eigen::MatrixXd> jacobian) const;

  /// row += vᵀ · ∂O^L/∂W at `pass` (one back-propagation of v, however many outputs),
  /// with the weights in OutputJacobian()'s order. Real-time safe.
  void AddOutputGradient(const ForwardPass& pass, const Eigen::Ref<const Eigen::VectorXd>& v,
                         BackpropWorkspace* workspace,
                         Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row) const;

  /// W += step_size · step, with step in OutputJacobian()'s order. Real-time safe.
  void AddToWeights(const Eigen::Ref<const Eigen::VectorXd>& step, double step_size);

  const std::vector<int>& layer_sizes() const { return layer_sizes_; }
  bool has_bias() const { return bias_; }
  int num_inputs() const { return layer_sizes_.front(); }
  int num_outputs() const { return layer_sizes_.back(); }
  /// weights()[l] maps layer l to layer l+1: rows = N^{l+1}, cols = N^l (+1 with bias,
  /// the last column being the bias).
  const std::vector<Eigen::MatrixXd>& weights() const { return weights_; }
  std::vector<Eigen::MatrixXd>& mutable_weights() { return weights_; }
  int num_weights() const;

 private:
  // δ^l of Eqs. 3-4 for output_error, into workspace->deltas.
  void ComputeDeltas(const ForwardPass& pass, const Eigen::Ref<const Eigen::VectorXd>& output_error,
                     BackpropWorkspace* workspace) const;

  std::vector<int> layer_sizes_;
  bool bias_;
  std::vector<Eigen::MatrixXd> weights_;
};

}  // namespace neurodmc::learner
