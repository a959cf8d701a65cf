#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "controller/constrained_moves.h"
#include "controller/move_limits.h"

namespace neurodmc::controller {

/// A set of CVs as a bit mask: bit i is CV i (at most kMaxOutputs CVs).
using OutputMask = std::uint32_t;

/// The DMC's gains with some CVs dropped from control (a bad measurement past its budget,
/// controller/BAD_VALUES.md): Eq. 8 with those CVs' weights Γ_i = 0, so that their rows no
/// longer pull the moves, and the constrained problem without their weights and limits.
/// One set of gains per subset of the CVs that may be dropped, all built at construction:
/// dropping a CV at run time computes nothing and allocates nothing (the hot path only
/// looks the subset up).
class DroppedOutputGains {
 public:
  /// The most CVs that may be dropped: 2^8 − 1 subsets of gains.
  static constexpr int kMaxDroppable = 8;
  static constexpr int kMaxOutputs = 32;

  /// The first-move gains of one subset, as Dmc uses them.
  struct Gains {
    OutputMask dropped = 0;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> first_move;
    Eigen::MatrixXd summed_first_move;            // K_Σ (nu × ny)
    std::optional<ConstrainedMoves> constrained;  // with limits
  };

  DroppedOutputGains() = default;
  /// @p dynamic_matrix: A (Eq. 5); @p gamma, @p lambda: Γ and Λ; @p limits: completed, or
  /// empty (no constrained problem); @p droppable: the CVs that may be dropped. Every
  /// nonempty subset but the whole set of CVs (nothing would be left to control: the
  /// controller holds instead) gets its gains. The least-squares problem is solved for its
  /// minimum-norm move, so that a CV dropped with Λ = 0 leaves the remaining problem
  /// solvable; with limits, the Hessian must stay positive definite.
  /// @throws std::invalid_argument for more than kMaxDroppable CVs, a CV out of range, or a
  /// constrained problem that a drop leaves singular (give Λ > 0).
  DroppedOutputGains(const Eigen::MatrixXd& dynamic_matrix, const Eigen::VectorXd& gamma,
                     const Eigen::VectorXd& lambda, const MoveLimits& limits,
                     int prediction_horizon, int control_horizon, OutputMask droppable);

  /// The gains without the CVs of @p dropped; null when that subset was not prepared.
  /// Real-time safe.
  const Gains* Find(OutputMask dropped) const;
  Gains* Find(OutputMask dropped);

  /// Every subset's constrained problem measures its limits from here (Dmc::SetLimitOrigin).
  void SetOrigin(const Eigen::Ref<const Eigen::VectorXd>& u_origin,
                 const Eigen::Ref<const Eigen::VectorXd>& y_origin);

  OutputMask droppable() const { return droppable_; }
  std::size_t size() const { return gains_.size(); }

 private:
  OutputMask droppable_ = 0;
  std::vector<Gains> gains_;
};

}  // namespace neurodmc::controller
