#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace neurodmc::plant {

/// What a real plant does to the controls it gets, on purpose and seeded, so that a test can
/// show what readback buys: hold the previous control instead of the new one on a fraction of
/// the samples (a late or lost control, deterministically in lockstep), and clip the MVs at
/// limits tighter than the controller's (a valve at its stop).
struct ControlFaultSpec {
  double hold_fraction = 0.0;  ///< in [0, 1]: the share of samples that keep the previous MVs
  std::uint64_t seed = 1;
  Eigen::VectorXd clip_min;  ///< absolute, one per MV; empty: no clipping
  Eigen::VectorXd clip_max;

  bool any() const { return hold_fraction > 0.0 || clip_min.size() > 0; }
};

/// Applies a ControlFaultSpec, sample by sample. Real-time safe after construction.
class ControlFaults {
 public:
  /// @throws std::invalid_argument when hold_fraction is outside [0, 1], or the limits are
  /// not one per MV each with min ≤ max, or not finite.
  ControlFaults(ControlFaultSpec spec, int num_inputs);

  /// @p previous: the MVs in force until now; @p u: the control the plant got, changed in
  /// place into what the plant applies.
  void Apply(const Eigen::VectorXd& previous, Eigen::VectorXd* u);

  long held() const { return held_; }
  long clipped() const { return clipped_; }

 private:
  ControlFaultSpec spec_;
  std::mt19937_64 random_;
  long held_ = 0;
  long clipped_ = 0;
};

}  // namespace neurodmc::plant
