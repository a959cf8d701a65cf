#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace neurodmc::controller {

/// How a step test moves the MVs: hold them at their base for `settle` samples, then step
/// each MV in turn, `repeats` times: +h for `hold` samples, back to the base for `hold`
/// samples, and, with `both_directions`, −h and back again (so that the even-order part of
/// a nonlinearity cancels in the fit). Only one MV is off its base at any time.
struct StepTestSettings {
  Eigen::VectorXd base;  ///< absolute MV values between steps (engineering units)
  Eigen::VectorXd step;  ///< h per MV, in the MV's units; non-zero
  int hold = 0;          ///< samples each level is held (≥ 1; the horizon lets each settle)
  int repeats = 1;       ///< steps per MV and direction (≥ 1); the fit averages them
  int settle = 0;        ///< samples at the base before the first step (≥ 0)
  bool both_directions = false;
};

/// One stretch of the plan during which the MVs do not move.
struct StepTestSegment {
  int start = 0;        ///< first sample
  int samples = 0;      ///< length
  int input = -1;       ///< the MV off its base (or just returned to it); −1 while settling
  int repeat = 0;       ///< 0-based
  double offset = 0.0;  ///< +h, −h, or 0 (at the base)
};

/// The schedule of a step test: the absolute MV value to apply at every sample.
class StepTestPlan {
 public:
  /// @throws std::invalid_argument on sizes that differ, a zero or non-finite step, a
  /// non-finite base, hold < 1, repeats < 1 or settle < 0; the message names the value.
  explicit StepTestPlan(StepTestSettings settings);

  int num_inputs() const { return static_cast<int>(settings_.base.size()); }
  int total_samples() const { return static_cast<int>(inputs_.rows()); }
  /// u(k), held over [k, k+1): row k of a total_samples() × num_inputs() matrix.
  const Eigen::MatrixXd& inputs() const { return inputs_; }
  /// u(k) for any k ≥ 0: the base beyond the end, so a plant is left where it started.
  Eigen::VectorXd InputAt(long k) const;
  const std::vector<StepTestSegment>& segments() const { return segments_; }
  /// The segment holding sample k (the last one beyond the end).
  const StepTestSegment& SegmentAt(long k) const;
  const StepTestSettings& settings() const { return settings_; }

  /// "settling", "u2 +0.1 (repeat 1/3)", …, for progress lines; names are 0-based MVs
  /// shown 1-based unless @p input_names gives them.
  std::string Describe(const StepTestSegment& segment,
                       const std::vector<std::string>& input_names = {}) const;

 private:
  StepTestSettings settings_;
  Eigen::MatrixXd inputs_;
  std::vector<StepTestSegment> segments_;
};

}  // namespace neurodmc::controller
