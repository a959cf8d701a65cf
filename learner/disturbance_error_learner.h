#pragma once

#include <Eigen/Core>
#include <vector>

#include "learner/bpp.h"
#include "learner/mlp.h"

namespace neurodmc::learner {

/// The settings of disturbance error learning.
struct LearnerSpec {
  double learning_rate = 0.0;    ///< η of Eq. 2.
  Eigen::VectorXd output_scale;  ///< U_n,j = output_scale_j · O^L_j; one per MV, > 0.
};

/// The neural feedforward half of Fig. 2: BPP + network + disturbance error learning.
///
/// Each sample, Step(D(k), ΔU_d(k)) first learns (Eqs. 12-13): the target is
/// T(k) = U_n(k-1) + ΔU_d(k), so the output error in network units is
/// ΔU_d(k) / output_scale, back-propagated through the forward pass that produced
/// U_n(k-1). Then it pushes D(k) into the BPP and computes U_n(k).
/// What the learner remembers between samples (for a checkpoint), besides the weights: the
/// BPP's history and the forward pass that produced U_n(k−1), which the next sample learns
/// through.
struct LearnerMemory {
  BppMemory bpp;
  bool has_previous = false;
  std::vector<Eigen::VectorXd> previous_pass;  ///< ForwardPass::layer_outputs
};

class DisturbanceErrorLearner {
 public:
  /// @throws std::invalid_argument when the sizes of the network, BPP and scales
  /// do not fit together, or η < 0.
  DisturbanceErrorLearner(Mlp network, Bpp bpp, LearnerSpec spec);

  /// Real-time safe. With learn = false (or on the first sample, when there is no
  /// earlier pass) the weights are not touched. Writes U_n(k) into u_network.
  /// Returns the squared norm of the scaled training error (0 when it did not learn).
  double Step(const Eigen::Ref<const Eigen::VectorXd>& disturbance,
              const Eigen::Ref<const Eigen::VectorXd>& delta_u_disturbance, bool learn,
              Eigen::Ref<Eigen::VectorXd> u_network);

  /// Makes U_n(k) again from the BPP's current input with the current weights, replacing the
  /// pass of the last Step() (the next Step() learns through this one). For weights that
  /// were replaced after that Step(), e.g. rolled back by the learning supervisor. Real-time
  /// safe; aborts if no Step() has run since the last Reset().
  void RecomputeOutput(Eigen::Ref<Eigen::VectorXd> u_network);

  /// Forgets the previous pass and the BPP history (the weights stay).
  void Reset();

  LearnerMemory memory() const;
  /// @throws std::invalid_argument when @p memory does not fit this network and BPP.
  void Restore(const LearnerMemory& memory);

  const Mlp& network() const { return network_; }
  Mlp& mutable_network() { return network_; }
  const Bpp& bpp() const { return bpp_; }
  const LearnerSpec& spec() const { return spec_; }
  int num_outputs() const { return network_.num_outputs(); }

 private:
  Mlp network_;
  Bpp bpp_;
  LearnerSpec spec_;
  ForwardPass passes_[2];
  int previous_ = 0;  // index of the pass that produced U_n(k-1)
  bool has_previous_ = false;
  BackpropWorkspace workspace_;
  Eigen::VectorXd output_error_;
};

}  // namespace neurodmc::learner
