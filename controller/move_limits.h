#pragma once

#include <Eigen/Core>

namespace neurodmc::controller {

/// The limits a constrained DMC (QDMC) keeps, in the plant's engineering units (absolute,
/// as on the wire). Every entry may be infinite: no limit there.
///
/// The MV limits are hard, on U = U_c + U_n (what the plant gets), over all N moves of the
/// control horizon: u_min ≤ U(k+j) ≤ u_max and |U(k+j) − U(k+j−1)| ≤ rate. The CV limits
/// are soft (y_min − ε ≤ ŷ(k+i) ≤ y_max + ε over the prediction horizon, ε ≥ 0, one slack
/// per CV weighted by y_weight far above the tracking terms), so that the problem is
/// always feasible when the MV limits are.
struct MoveLimits {
  Eigen::VectorXd u_min, u_max;  ///< one per MV; empty: none
  Eigen::VectorXd rate;          ///< the largest move per sample, > 0, one per MV; empty: none
  Eigen::VectorXd y_min, y_max;  ///< one per CV; empty: none
  Eigen::VectorXd y_weight;      ///< the slack's weight per CV, > 0; empty: the default

  /// The slack weight when none is given: far above Γ² (tracking weights are O(1)), far below
  /// what would make the Hessian ill-conditioned.
  static constexpr double kDefaultCvWeight = 1e4;

  bool has_inputs() const { return u_min.size() > 0 || u_max.size() > 0 || rate.size() > 0; }
  bool has_outputs() const { return y_min.size() > 0 || y_max.size() > 0; }
  bool empty() const { return !has_inputs() && !has_outputs(); }

  /// Every vector given at full size (infinite where none), the default weights filled in.
  /// @throws std::invalid_argument on a wrong size, a NaN, min > max, a rate ≤ 0 or a
  /// weight ≤ 0, naming the entry.
  MoveLimits Completed(int num_inputs, int num_outputs) const;

  /// Whether @p u (absolute) is within [u_min, u_max] (to round-off); true without limits.
  bool Admits(const Eigen::Ref<const Eigen::VectorXd>& u) const;
};

}  // namespace neurodmc::controller
