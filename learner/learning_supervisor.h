#pragma once

#include <Eigen/Core>
#include <vector>

#include "learner/mlp.h"
#include "learner/window_rms.h"

namespace neurodmc::learner {

/// Why the supervisor stopped the learning (learner/SUPERVISOR.md explains each).
enum class SupervisorCriterion {
  kNone,                 ///< nothing tripped
  kNonFiniteWeights,     ///< a weight is NaN or ±Inf
  kWeightsExploded,      ///< the RMS weight is far above the last good one, or above the cap
  kTrainingErrorRising,  ///< a window's RMS ΔU_d / output_scale rose far above the lowest
  kTrackingErrorHigh,    ///< a window's RMS (r − y) / cv_scale rose far above the reference
  kTrackingAboveBest,    ///< a window's RMS (r − y) / cv_scale rose above the best window's
};

/// A stable name for logs and status messages, e.g. "training_error_rising".
const char* ToString(SupervisorCriterion criterion);

/// The settings of the learning supervisor. The defaults, and how they were chosen, are in
/// learner/SUPERVISOR.md.
struct SupervisorSettings {
  bool enabled = true;  ///< false: Observe() does nothing and never triggers.
  /// Samples with learning on per window, ≥ 2. The window criteria compare windows with each
  /// other, so a window must hold comparable disturbances: a whole period of a repeating
  /// pattern, or about 10 disturbance events. 300 is one Wood-Berry training cycle.
  int window = 300;

  /// kWeightsExploded when RMS weight > weight_growth_limit · max(last good RMS weight,
  /// weight_rms_floor), > 1. The floor keeps tiny initial weights (U_n ≈ 0) from making the
  /// bound so tight that normal early learning trips it.
  double weight_growth_limit = 10.0;
  double weight_rms_floor = 0.05;  ///< > 0, in weight units (inputs and outputs are ~±1).
  double weight_rms_limit = 20.0;  ///< > 0: the absolute cap on the RMS weight.

  /// kTrainingErrorRising when a window's RMS of ΔU_d / output_scale exceeds
  /// training_rise_factor · max(lowest window RMS since the (re)start, training_rms_floor).
  double training_rise_factor = 4.0;  ///< > 1
  double training_rms_floor = 1e-3;   ///< ≥ 0, network output units: a near-zero lowest.

  /// kTrackingErrorHigh when a window's RMS of (r − y) / cv_scale exceeds
  /// tracking_factor · max(reference, tracking_rms_floor). The reference is
  /// tracking_reference when > 0, else the RMS of the first full window after the (re)start
  /// (the network as it was when learning started, before learning could change it much).
  double tracking_factor = 2.0;      ///< > 1
  double tracking_reference = 0.0;   ///< ≥ 0; 0 = take it from the first window.
  double tracking_rms_floor = 1e-3;  ///< ≥ 0, in cv_scale units; a quiet first window.
  /// kTrackingAboveBest when a window's RMS of (r − y) / cv_scale exceeds
  /// tracking_best_factor · max(the best window's since the (re)start, tracking_rms_floor):
  /// learning that drifts away from its best (the rollback restores the best weights). An
  /// RMS factor: 1.1 is 1.21 × the best window's ISE. 0, the default here, turns the check
  /// off; a scenario turns it on at kScenarioTrackingBestFactor (learner/LEARNING.md).
  double tracking_best_factor = 0.0;
  /// kTrackingAboveBest needs this many windows in a row above the bound, ≥ 1: an early
  /// window of learning may rise once and then fall below the best, a drift does not.
  int tracking_best_windows = 3;
  /// One per CV, > 0: the tracking error of CV i counts as (r_i − y_i) / cv_scale_i. Empty
  /// means 1 for every CV.
  Eigen::VectorXd cv_scale;
};

/// The tracking_best_factor a scenario's supervisor has unless it sets one.
inline constexpr double kScenarioTrackingBestFactor = 1.1;

/// What the caller hands the supervisor each sample. The vectors are viewed, not copied:
/// pass vectors (or Maps, segments), not expressions such as `r - y`, which a Ref would
/// evaluate into a temporary that allocates.
struct SupervisorSample {
  /// The scaled training error of this sample's learning step, ΔU_d(k) / output_scale, one
  /// per MV (network output units).
  Eigen::Ref<const Eigen::VectorXd> training_error;
  /// The CV tracking error r(k) − y(k) in deviation units, one per CV (unscaled: the
  /// supervisor applies cv_scale).
  Eigen::Ref<const Eigen::VectorXd> tracking_error;
  /// Whether the network learned at this sample. Only such samples make up windows.
  bool learning = false;
};

/// The answer to one sample. `rollback` is true exactly once per trigger: the caller then
/// calls RestoreLastGood(), stops learning (the supervisor is paused) and logs the reason.
struct SupervisorVerdict {
  bool rollback = false;
  SupervisorCriterion criterion = SupervisorCriterion::kNone;
  double value = 0.0;  ///< what crossed the bound (an RMS; NaN for non-finite weights)
  double limit = 0.0;  ///< the bound it crossed
};

/// Watches online learning and stops a run that goes bad (learner/SUPERVISOR.md).
///
/// Every sample it checks the weights: non-finite, or an RMS weight far above the last good
/// one's (or above an absolute cap), trigger at once. Samples with learning on are grouped
/// into windows of `window` consecutive samples; at the end of each window it triggers when
/// the RMS of the scaled training error ΔU_d / output_scale has risen far above the lowest
/// window since learning (re)started, or when the RMS tracking error is far above the
/// reference. A window that passes every check, and whose tracking RMS is not above the
/// last good window's, becomes the last good weights (copied into preallocated matrices).
/// On a trigger it pauses until Resume(); while paused Observe() does nothing.
///
/// Real-time safe after construction: Observe(), RestoreLastGood() and Resume() neither
/// allocate nor throw (sizes that do not fit abort, as a programming error).
class LearningSupervisor {
 public:
  /// Sizes the snapshot for `network`, whose current weights become the last good ones.
  /// @throws std::invalid_argument on a setting out of range (the message names it), a
  /// cv_scale whose size is not num_cvs, num_cvs < 1, or non-finite weights.
  LearningSupervisor(const Mlp& network, int num_cvs, SupervisorSettings settings = {});

  /// One sample, after the learner's step (so `network` holds the weights that step left).
  SupervisorVerdict Observe(const SupervisorSample& sample, const Mlp& network);

  /// Copies the last good weights into `network` (same layer sizes), without allocating.
  void RestoreLastGood(Mlp* network) const;

  /// The operator's command: clears the pause and restarts the windows (the lowest training
  /// RMS, the automatic reference, the window under way) from `network`'s current weights,
  /// which become the last good ones. Call it too after the weights were replaced (loaded,
  /// reset). Weights that are non-finite or above the cap are not taken: the old snapshot
  /// stays, and the next Observe() triggers on them.
  void Resume(const Mlp& network);

  bool paused() const { return paused_; }
  int triggers() const { return triggers_; }
  SupervisorCriterion last_reason() const { return last_reason_; }
  const SupervisorSettings& settings() const { return settings_; }

  /// Full windows since the (re)start.
  int windows() const { return windows_; }
  /// The tracking reference in use (before the floor); 0 until the first window gave it.
  double tracking_reference() const { return reference_; }
  /// The lowest training RMS of a window since the (re)start; +Inf before the first.
  double lowest_training_rms() const { return lowest_training_rms_; }
  /// The RMS of the last full window (0 before the first).
  double last_training_rms() const { return last_training_rms_; }
  double last_tracking_rms() const { return last_tracking_rms_; }
  /// The RMS weight of the last good weights, and the window that gave them (0: the weights
  /// at the (re)start).
  double last_good_weight_rms() const { return good_weight_rms_; }
  int last_good_window() const { return good_window_; }
  const std::vector<Eigen::MatrixXd>& last_good_weights() const { return good_weights_; }

 private:
  SupervisorVerdict Trigger(SupervisorCriterion criterion, double value, double limit);
  SupervisorVerdict EndWindow(double weight_rms, const Mlp& network);
  void Restart(const Mlp& network);
  void TakeSnapshot(const Mlp& network, double weight_rms);
  void ClearWindow();

  SupervisorSettings settings_;
  int windows_above_best_ = 0;  // consecutive windows above tracking_best_factor × the best
  int num_mvs_;
  int num_cvs_;
  // The window under way: ΔU_d / output_scale, and (r − y) / cv_scale.
  WindowRms training_;
  WindowRms tracking_;
  std::vector<Eigen::MatrixXd> good_weights_;
  double good_weight_rms_ = 0.0;
  double good_tracking_rms_ = 0.0;
  int good_window_ = 0;

  bool paused_ = false;
  int triggers_ = 0;
  SupervisorCriterion last_reason_ = SupervisorCriterion::kNone;

  int windows_ = 0;
  double lowest_training_rms_ = 0.0;
  double reference_ = 0.0;
  bool has_reference_ = false;
  double last_training_rms_ = 0.0;
  double last_tracking_rms_ = 0.0;
};

}  // namespace neurodmc::learner
