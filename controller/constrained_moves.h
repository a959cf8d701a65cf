#pragma once

#include <Eigen/Core>

#include "controller/dense_qp_solver.h"
#include "controller/move_limits.h"

namespace neurodmc::controller {

/// What one constrained step decided.
struct ConstrainedMove {
  QpStatus status = QpStatus::kOptimal;
  bool constrained = false;  ///< a constraint was active (the move differs from K e)
  bool fallback = false;     ///< the QP failed: the move is K e's first, clipped
};

/// The QDMC problem of one DMC: Eq. 8's objective ‖Γ(AΔU − e)‖² + ‖ΛΔU‖² over the N moves,
/// subject to MoveLimits, as the dense QP min ½xᵀHx + gᵀx, Cx ≥ b with x = [ΔU; ε]:
/// H = 2(AᵀΓ²A + Λ²) (and 2w for the CV slacks ε), g = −2AᵀΓ²e (and w); H and C are fixed,
/// so they are built once, and each sample only fills g and b. Without an active
/// constraint its solution is K e (to round-off).
///
/// The MV rows bound U(k+j) = u_op + U_c(k−1) + ΔU(k) + … + ΔU(k+j) + U_n(k): the network's
/// U_n is held over the horizon (it follows the disturbance, which DMC does not predict).
/// The CV rows bound ŷ(k+i) = Ŷ*(k+i) + d̂(k) + (AΔU)_i, i = 1..P, with the slack.
class ConstrainedMoves {
 public:
  /// @p dynamic_matrix: A of Eq. 5; @p gamma, @p lambda: the diagonals of Γ and Λ (one per
  /// CV, one per MV); @p limits: completed (MoveLimits::Completed).
  ConstrainedMoves(const Eigen::MatrixXd& dynamic_matrix, const Eigen::VectorXd& gamma,
                   const Eigen::VectorXd& lambda, MoveLimits limits, int num_outputs,
                   int num_inputs);

  /// The first move ΔU_c(k) into @p first_move, deviations. @p error: e = e_m + e_d (P·ny);
  /// @p setpoint: R (deviation, one per CV); @p u_dmc_before: U_c(k−1); @p u_network,
  /// @p u_network_before: U_n(k) and U_n(k−1); @p unconstrained_first: K e's first move, the
  /// fallback. The origin (u_op, y_op) turns the absolute limits into deviations.
  /// Real-time safe: no allocation.
  ConstrainedMove Solve(const Eigen::Ref<const Eigen::VectorXd>& error,
                        const Eigen::Ref<const Eigen::VectorXd>& setpoint,
                        const Eigen::Ref<const Eigen::VectorXd>& u_dmc_before,
                        const Eigen::Ref<const Eigen::VectorXd>& u_network,
                        const Eigen::Ref<const Eigen::VectorXd>& u_network_before,
                        const Eigen::Ref<const Eigen::VectorXd>& unconstrained_first,
                        Eigen::Ref<Eigen::VectorXd> first_move);

  /// Where the absolute limits are measured from (the operating point; set again when it is
  /// captured).
  void SetOrigin(const Eigen::Ref<const Eigen::VectorXd>& u_origin,
                 const Eigen::Ref<const Eigen::VectorXd>& y_origin);

  const MoveLimits& limits() const { return limits_; }
  const DenseQpSolver& solver() const { return solver_; }
  int num_rows() const { return static_cast<int>(c_.rows()); }

 private:
  void FillBounds(const Eigen::Ref<const Eigen::VectorXd>& error,
                  const Eigen::Ref<const Eigen::VectorXd>& setpoint,
                  const Eigen::Ref<const Eigen::VectorXd>& u_dmc_before,
                  const Eigen::Ref<const Eigen::VectorXd>& u_network,
                  const Eigen::Ref<const Eigen::VectorXd>& u_network_before);
  void Clip(const Eigen::Ref<const Eigen::VectorXd>& u_dmc_before,
            const Eigen::Ref<const Eigen::VectorXd>& u_network,
            const Eigen::Ref<const Eigen::VectorXd>& u_network_before,
            Eigen::Ref<Eigen::VectorXd> first_move) const;

  MoveLimits limits_;
  int ny_, nu_, p_, n_, slacks_;
  Eigen::MatrixXd weighted_a_t_;  // −2AᵀΓ²: g's ΔU part = weighted_a_t_ · e
  Eigen::MatrixXd c_;             // the rows, fixed
  Eigen::VectorXd b_, g_, x_;
  Eigen::VectorXd u_origin_, y_origin_;
  DenseQpSolver solver_;
};

}  // namespace neurodmc::controller
