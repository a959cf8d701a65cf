#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "controller/dropped_output_gains.h"

namespace neurodmc::controller {

/// What the controller makes of one CV's measurement (controller/BAD_VALUES.md). The values
/// are those of ControllerStatus::cv_state on the wire.
enum class CvState : std::uint8_t {
  kGood = 0,       ///< its reading is used
  kPredicted = 1,  ///< PRED: bad or missing, predicted from the model (d̂ held)
  kDropped = 2,    ///< DROP: bad past its budget, out of the DMC (its row removed)
  kShed = 3,       ///< SHED: a critical CV bad past its budget; the controller holds the MVs
};

/// "GOOD", "PRED", "DROP", "SHED".
const char* ToString(CvState state);

/// Per CV, what the controller does with a bad reading (non-finite, or outside its valid
/// range): predict it for up to `budget` samples, then drop it from control or, when it is
/// `critical`, shed the controller to hold. A CV with budget −1 is not handled: a bad reading
/// of it rejects the whole sample (the MVs are held), as without a policy.
struct BadValuePolicy {
  Eigen::VectorXi budget;      ///< one per CV (−1: not handled); empty: no policy at all
  std::vector<bool> critical;  ///< one per CV (or empty: none is)
  /// A CV that comes back from DROP or SHED (every CV, after SHED) returns through its set
  /// point: it ramps from where the CV is to the operator's over this many samples, so that
  /// the return is bumpless.
  int return_samples = 10;

  bool empty() const { return budget.size() == 0; }
  bool Handles(int cv) const { return cv < budget.size() && budget[cv] >= 0; }
  bool Critical(int cv) const {
    return cv < static_cast<int>(critical.size()) && critical[static_cast<std::size_t>(cv)];
  }
  /// The CVs that may be dropped (handled and not critical).
  OutputMask Droppable() const;
  /// @throws std::invalid_argument on sizes other than @p num_outputs, a budget below −1,
  /// a critical CV that is not handled, return_samples < 1, or more CVs than OutputMask has.
  void Validate(int num_outputs) const;
};

/// The state of every CV of one loop from sample to sample: counts each CV's bad reads in a
/// row and moves it GOOD → PRED → DROP (or SHED) → GOOD, and keeps the set-point ramp of
/// the CVs that come back. Pure logic; after construction it allocates nothing.
class CvHealth {
 public:
  CvHealth() = default;
  /// @throws std::invalid_argument as BadValuePolicy::Validate.
  CvHealth(BadValuePolicy policy, int num_outputs);

  bool enabled() const { return !policy_.empty(); }
  /// Whether a bad reading of @p cv is handled here (otherwise it rejects the sample).
  bool Handles(int cv) const { return policy_.Handles(cv); }

  /// One sample: @p bad marks the CVs without a good reading (all handled ones), @p y the
  /// measurement (deviations; the bad entries are ignored). A CV that comes back starts its
  /// ramp from its value in @p y.
  void Update(const Eigen::Array<bool, Eigen::Dynamic, 1>& bad,
              const Eigen::Ref<const Eigen::VectorXd>& y);
  /// The set point the DMC works towards this sample: @p target (deviations) but for the
  /// CVs that ramp back, which move from where they came back towards it. Call once per
  /// sample stepped, after Update: it advances the ramps.
  void RampSetpoint(const Eigen::Ref<const Eigen::VectorXd>& target, Eigen::VectorXd* setpoint);

  CvState state(int cv) const { return states_[static_cast<std::size_t>(cv)]; }
  const std::vector<CvState>& states() const { return states_; }
  OutputMask predicted() const { return predicted_; }
  OutputMask dropped() const { return dropped_; }
  /// Whether the controller holds the MVs: a critical CV is shed, or every CV is dropped.
  bool shed() const { return shed_; }
  /// Whether any CV is not GOOD or still ramps back: learning pauses (ΔU_d is not the
  /// disturbance's when a CV is predicted, dropped or on its way back).
  bool degraded() const { return predicted_ != 0 || dropped_ != 0 || shed_ || ramping_ != 0; }

  /// Bad readings handled so far, and how many times a CV was dropped and the controller shed.
  std::uint64_t bad_reads() const { return bad_reads_; }
  std::uint64_t drops() const { return drops_; }
  std::uint64_t sheds() const { return sheds_; }

  /// Back to every CV GOOD (a restart from a checkpoint, a new run); the counters stay.
  void Reset();

 private:
  void StartRamp(int cv, double from);

  BadValuePolicy policy_;
  int ny_ = 0;
  std::vector<CvState> states_;
  std::vector<int> bad_in_a_row_;
  std::vector<int> ramp_left_;  // samples of its return ramp still to go
  Eigen::VectorXd ramp_from_;   // where its return ramp started (deviation)
  OutputMask predicted_ = 0, dropped_ = 0, ramping_ = 0;
  bool shed_ = false;
  std::uint64_t bad_reads_ = 0, drops_ = 0, sheds_ = 0;
};

}  // namespace neurodmc::controller
