#pragma once

namespace neurodmc::controller {

/// The share of samples whose control did not reach the plant in time, as the controller
/// sees it: a sample that never came (no control was sent for it) and a control whose
/// readback says the MVs before it stayed (late or lost) count as lost, a control applied as
/// sent (or clipped, or without readback) as arrived. Forgets exponentially, over about
/// kSamples samples; 0 on a path that never lost one, so the plain DMC plans there.
class ControlLossEstimate {
 public:
  static constexpr double kSamples = 20.0;

  void Add(bool lost) { share_ += ((lost ? 1.0 : 0.0) - share_) / kSamples; }
  double share() const { return share_; }
  /// Goes on from a share of a memory (clamped to [0, 1]).
  void Restore(double share) { share_ = share > 0.0 ? (share < 1.0 ? share : 1.0) : 0.0; }

 private:
  double share_ = 0.0;
};

}  // namespace neurodmc::controller
