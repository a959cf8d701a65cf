#pragma once

#include <Eigen/Core>

namespace neurodmc::controller {

/// Eq. 8 as the least-squares problem min ‖[ΓA; Λ] ΔU − [Γe; 0]‖ over the N moves: its
/// matrix [ΓA; Λ] and the right-hand side [Γ; 0] that maps the error e (P·ny) to it, so that
/// K = solve(matrix, right). Dmc solves it by Householder QR, DroppedOutputGains for its
/// minimum-norm solution.
struct GainProblem {
  Eigen::MatrixXd matrix;  ///< (P·ny + N·nu) × (N·nu)
  Eigen::MatrixXd right;   ///< (P·ny + N·nu) × (P·ny)
};

/// @p dynamic_matrix: A (Eq. 5); @p gamma and @p lambda: the diagonals of Γ (one per CV) and
/// Λ (one per MV), repeated over P and N here.
GainProblem MakeGainProblem(const Eigen::MatrixXd& dynamic_matrix, const Eigen::VectorXd& gamma,
                            const Eigen::VectorXd& lambda, int prediction_horizon,
                            int control_horizon);

}  // namespace neurodmc::controller
