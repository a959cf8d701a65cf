#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "learner/bpp.h"
#include "learner/filtered_jacobian.h"
#include "learner/mlp.h"

namespace neurodmc::learner {

/// How the weights learn from a sample (learner/LEARNING.md).
enum class LearnerUpdate {
  /// Eqs. 12-13: ΔU_d(k) is the error of U_n(k−1) alone, back-propagated with a fixed η.
  kPaper,
  /// A regularised Gauss-Newton step on ½‖e(k)‖², where e(k) is the weighted CV error and
  /// d̂(k) (LearnerSpec::tracking_weight, estimate_weight), which hold the network's own past
  /// outputs through the closed loop and the model: through the passes of U_n(k−1) …
  /// U_n(k−M), each weighted by what its output did to e(k) (LearnerSpec::network_effect).
  /// η is about the fraction of e(k) removed per sample, whatever the plant's units.
  kFiltered,
};

/// The settings of disturbance error learning.
struct LearnerSpec {
  double learning_rate = 0.0;    ///< η of Eq. 2 (kPaper), or the normalised step (kFiltered)
  Eigen::VectorXd output_scale;  ///< U_n,j = output_scale_j · O^L_j; one per MV, > 0.
  LearnerUpdate update = LearnerUpdate::kPaper;
  /// kFiltered only: A_j = ∂e(k)/∂O^L(k−j), j = 1..M (ne × nu each): what a unit of the
  /// network's output at k−j does to the error e(k) that Step() is given, through the
  /// plant's model (controller::NetworkEffect). The BPP's lookback must be at least M − 1.
  std::vector<Eigen::MatrixXd> network_effect{};
  /// kFiltered only: what e(k) is made of, composed by the caller (controller::NeuralDmc):
  /// e(k) = [tracking_weight ⊙ (Y − R)(k); estimate_weight ⊙ d̂(k)], an empty weight leaving
  /// its part out. network_effect's rows follow the same order.
  Eigen::VectorXd tracking_weight{};
  Eigen::VectorXd estimate_weight{};
  /// kFiltered only: λ of the step, as a fraction of (Σ_j ‖A_j‖)² (it bounds the step while
  /// the weights are tiny).
  double regularization = 0.01;
};

/// What the learner remembers between samples (for a checkpoint), besides the weights: the
/// BPP's history and the forward pass that produced U_n(k−1), which the next sample learns
/// through.
struct LearnerMemory {
  BppMemory bpp;
  bool has_previous = false;
  std::vector<Eigen::VectorXd> previous_pass;  ///< ForwardPass::layer_outputs
};

/// The neural feedforward half of Fig. 2: BPP + network + disturbance error learning.
///
/// Each sample, Step(D(k), ΔU_d(k)) first learns. With kPaper (Eqs. 12-13) the target is
/// T(k) = U_n(k-1) + ΔU_d(k), so the output error in network units is
/// ΔU_d(k) / output_scale, back-propagated through the forward pass that produced
/// U_n(k-1). With kFiltered the error e(k) the caller gives goes back through the passes of
/// U_n(k−1) … U_n(k−M), each through its effect on it (learner/LEARNING.md). Then it pushes
/// D(k) into the BPP and computes U_n(k).
class DisturbanceErrorLearner {
 public:
  /// @throws std::invalid_argument when the sizes of the network, BPP and scales
  /// do not fit together, or η < 0.
  DisturbanceErrorLearner(Mlp network, Bpp bpp, LearnerSpec spec);

  /// Real-time safe. With learn = false (or on the first sample, when there is no
  /// earlier pass) the weights are not touched. Writes U_n(k) into u_network.
  /// @p filtered_error is e(k), one per row of the A_j (kFiltered only; empty for kPaper).
  /// Returns ‖ΔU_d / output_scale‖² (0 when it did not learn).
  double Step(const Eigen::Ref<const Eigen::VectorXd>& disturbance,
              const Eigen::Ref<const Eigen::VectorXd>& delta_u_disturbance, bool learn,
              Eigen::Ref<Eigen::VectorXd> u_network,
              const Eigen::Ref<const Eigen::VectorXd>& filtered_error = Eigen::VectorXd());

  /// Computes ahead what the next Step()'s filtered update needs that no new sample changes:
  /// Φ = Σ_j A_j ∂O(k−j)/∂W from the BPP's inputs and the current weights, and the factorised
  /// ΦΦᵀ + λI. The next Step() then only solves, steps the weights and runs the forward pass,
  /// so a caller that prepares after answering keeps this work off the answer's path. No
  /// result changes: Step() computes the same itself when nothing is prepared, and whatever
  /// changes the weights or the BPP first (Step, mutable_network(), Reset, Restore) discards
  /// it. Does nothing for kPaper or before the first Step(). Real-time safe.
  void PrepareNextStep();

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
  /// Discards what PrepareNextStep() made: the weights may change through it.
  Mlp& mutable_network() {
    prepared_ = false;
    return network_;
  }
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
  int error_size_ = 0;  // kFiltered: rows of A_j
  // kFiltered: ‖A_j‖_F per j, and scratch for the passes of U_n(k−j) and the step.
  void LearnFiltered(const Eigen::Ref<const Eigen::VectorXd>& error);
  void ComputeFilteredJacobian();  // Φ and the factorised ΦΦᵀ + λI, into the members below
  bool prepared_ = false;          // true: they already hold what the next Step() needs
  Eigen::VectorXd effect_norm_;
  std::optional<FilteredJacobian> jacobian_;  // kFiltered: makes Φ
  // Φ = Σ_j A_j ∂O(k−j)/∂W, row-major: it is filled row by row.
  FilteredJacobian::RowMajorMatrix filtered_jacobian_;
  Eigen::MatrixXd gram_;  // ΦΦᵀ + λI
  Eigen::LDLT<Eigen::MatrixXd> gram_solver_;
  Eigen::VectorXd projected_error_, weight_step_;
  double regularization_floor_ = 0.0;  // λ
};

}  // namespace neurodmc::learner
