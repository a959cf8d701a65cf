#pragma once

#include <Eigen/Core>

namespace neurodmc::metrics {

/// What one cycle of a closed loop cost.
struct CycleStats {
  Eigen::VectorXd ise;      ///< per CV: T · Σ_k (r(k) − y(k))² over the cycle
  Eigen::VectorXd dud_rms;  ///< per MV: RMS of the first move of ΔU_d over the cycle
  double Total() const { return ise.sum(); }
};

/// Sums a cycle's ISE and ΔU_d sample by sample. The in-process loop and the monitor both
/// use it, so the same samples give bit-identical figures in either.
class CycleAccumulator {
 public:
  CycleAccumulator(int num_outputs, int num_inputs, double sample_time);

  /// Sample k: the measurement y(k), the set point r(k), and ΔU_d(k) (first moves).
  void Add(const Eigen::Ref<const Eigen::VectorXd>& y, const Eigen::Ref<const Eigen::VectorXd>& r,
           const Eigen::Ref<const Eigen::VectorXd>& delta_u_disturbance);

  int samples() const { return samples_; }
  /// The cycle so far; RMS over the samples added.
  CycleStats Stats() const;
  void Reset();

 private:
  double sample_time_;
  Eigen::VectorXd ise_;
  Eigen::VectorXd dud_squares_;
  int samples_ = 0;
};

}  // namespace neurodmc::metrics
