#pragma once

#include <Eigen/Core>

namespace neurodmc::controller {

enum class QpStatus { kOptimal, kInfeasible, kIterationLimit, kBadInput };

/// "optimal", "infeasible", "iteration limit", "bad input".
const char* ToString(QpStatus status);

/// A small dense convex QP, the constrained DMC (QDMC) step:
///
///   min ½ xᵀ H x + gᵀ x  subject to  C x ≥ b,
///
/// row i of C with b_i; a row whose b_i is −∞ is absent this solve. H is fixed at
/// construction and positive definite; g, C and b change from solve to solve.
///
/// The dual active-set method of Goldfarb & Idnani (1983): it starts from the unconstrained
/// minimum −H⁻¹g, adds the most violated constraint (by distance to its hyperplane) and
/// drops those whose multiplier would turn negative, so every iterate is dual feasible. It
/// keeps J = L⁻ᵀQ and R (Jᵀ N = [R; 0], N the active rows as columns) up to date: a
/// Householder reflection of J's free columns on each addition, Givens rotations on each
/// drop. A violated constraint whose direction lies in the span of the active ones
/// (‖J₂ᵀc‖ ≤ 1e-10 ‖Jᵀc‖) takes dual steps (drops, x fixed) instead; when none is possible
/// the problem is infeasible, unless the violation is at rounding level (1e-10 of the terms
/// of c = N r): then the row is implied by the active ones (a degenerate vertex) and left
/// out until the next drop. At the optimum x and the multipliers are recomputed from the
/// factors of the final active set, which removes the drift of the step-by-step updates.
///
/// A row counts as met when (C x − b)_i ≥ −1e-12 · (|b_i| + ‖c_i‖₁ ‖x‖∞). A row that is
/// all zeros is met when b_i ≤ 0 and makes the problem infeasible when b_i > 0 (so does
/// b_i = +∞).
class DenseQpSolver {
 public:
  /// Factors H once (Cholesky, L Lᵀ; only its lower triangle is read) and sizes every
  /// workspace for n = H.rows() and max_constraints rows. max_iterations bounds the
  /// active-set changes (additions and drops) of one solve; 0 means 4 · (n + max_constraints).
  /// @throws std::invalid_argument when H is not square, not symmetric (to 1e-12 relative),
  /// not positive definite (a Cholesky pivot ≤ n·ε·max Hᵢᵢ), or non-finite, when n < 1, or
  /// when max_constraints or max_iterations is negative.
  DenseQpSolver(const Eigen::MatrixXd& hessian, int max_constraints, int max_iterations = 0);

  /// Solves with this g (size n), C (rows ≤ max_constraints, cols = n; any cols when it has
  /// no rows) and b (size C.rows()). Writes x (size n). Warm start: the constraints active
  /// at the end of the previous Solve (same row indices, where still present and
  /// independent) are made active first, all at once; those with a negative multiplier at
  /// that equality-constrained minimum are dropped, and the dual method goes on from
  /// there. The solution does not depend on it. On kInfeasible or kIterationLimit x holds
  /// the last iterate (the caller falls back) and active_set() the constraints active
  /// there. On kBadInput (a size mismatch, a non-finite g or C, a NaN in b) x is untouched,
  /// no constraint is active and the next solve starts cold.
  /// Real-time safe: no allocation (every workspace is sized in the constructor), no
  /// exceptions.
  [[nodiscard]] QpStatus Solve(const Eigen::Ref<const Eigen::VectorXd>& g,
                               const Eigen::Ref<const Eigen::MatrixXd>& C,
                               const Eigen::Ref<const Eigen::VectorXd>& b,
                               Eigen::Ref<Eigen::VectorXd> x);

  /// Forgets the active set: the next Solve starts from −H⁻¹g alone.
  void ClearWarmStart() { num_warm_ = 0; }

  /// Active-set changes (additions and drops) of the last Solve.
  int iterations() const { return iterations_; }
  /// Row indices of the constraints active at the solution of the last Solve, and their
  /// Lagrange multipliers (≥ 0), in the same order; the first num_active() entries are
  /// valid.
  int num_active() const { return num_active_; }
  const Eigen::VectorXi& active_set() const { return active_; }
  const Eigen::VectorXd& multipliers() const { return u_; }
  /// Multiplier per constraint row of the last solve (0 for inactive rows), size
  /// max_constraints.
  const Eigen::VectorXd& row_multipliers() const { return row_multipliers_; }
  int num_variables() const { return n_; }
  int max_constraints() const { return max_m_; }

 private:
  // Makes last solve's active rows active again and drops those with negative multipliers
  // until the equality-constrained minimum is dual feasible (a start for the dual method).
  QpStatus WarmStart(const Eigen::Ref<const Eigen::VectorXd>& g,
                     const Eigen::Ref<const Eigen::MatrixXd>& C,
                     const Eigen::Ref<const Eigen::VectorXd>& b);
  // Step 2 of Goldfarb-Idnani for the violated row p (in c_p_, slack s_p): partial and
  // dual steps until p is active (kOptimal), or kInfeasible, or kIterationLimit. A row
  // dependent on the active ones and violated only at rounding level is set aside as
  // implied instead (kOptimal).
  QpStatus AddViolated(int p, const Eigen::Ref<const Eigen::VectorXd>& b, double s_p);
  // Rotates Jᵀc (in d_) into R: row p joins the active set with multiplier u_p.
  void AddConstraint(int p, double u_p);
  // Removes the active constraint at position k and restores R to triangular.
  void DropConstraint(int k);
  // x and the multipliers of the active set's equality-constrained minimum, from J and R.
  void SolveActiveSet(const Eigen::Ref<const Eigen::VectorXd>& g,
                      const Eigen::Ref<const Eigen::VectorXd>& b);
  // SolveActiveSet at the optimum, which removes the drift of the step-by-step updates;
  // kept when no worse than the iterate.
  void Polish(const Eigen::Ref<const Eigen::VectorXd>& g,
              const Eigen::Ref<const Eigen::MatrixXd>& C,
              const Eigen::Ref<const Eigen::VectorXd>& b);
  // slack_ = C x − b.
  void ComputeSlack(const Eigen::Ref<const Eigen::MatrixXd>& C,
                    const Eigen::Ref<const Eigen::VectorXd>& b);
  // The most violated inactive row (by distance to its hyperplane), or −1 when all are met.
  int MostViolated(const Eigen::Ref<const Eigen::VectorXd>& b, double x_norm) const;
  bool Violated(int i, double b_i, double x_norm) const;
  // Whether dependent row p (c_p = N r, r in step_r_) is violated only at rounding level.
  bool Implied(int p, const Eigen::Ref<const Eigen::VectorXd>& b, double s_p) const;

  int n_, max_m_, max_iterations_;
  Eigen::MatrixXd lower_;  // L of H = L Lᵀ
  Eigen::MatrixXd j0_;     // L⁻ᵀ, J at the start of every solve
  Eigen::MatrixXd j_;      // J = L⁻ᵀ Q
  Eigen::MatrixXd r_;      // R, upper triangular, the first q columns in use
  Eigen::VectorXd x_, d_, z_, step_r_, c_p_, work_, x_saved_, u_saved_;
  Eigen::VectorXi active_;  // row index per active position (first q)
  Eigen::VectorXd u_;       // multiplier per active position (first q)
  int q_ = 0;
  int num_rows_ = 0;     // rows of this solve's C
  int num_implied_ = 0;  // rows set aside as implied
  // Per row, sized max_constraints.
  Eigen::VectorXd slack_;  // C x − b
  Eigen::VectorXd norm2_;  // ‖c_i‖₂
  Eigen::VectorXd norm1_;  // ‖c_i‖₁
  Eigen::VectorXd row_multipliers_;
  Eigen::Matrix<signed char, Eigen::Dynamic, 1> state_;
  int iterations_ = 0;
  int num_active_ = 0;
  int num_warm_ = 0;  // the first num_warm_ entries of active_ are the warm start
};

}  // namespace neurodmc::controller
