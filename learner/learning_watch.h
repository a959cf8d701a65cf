#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <iterator>
#include <string>
#include <vector>

#include "learner/learning_supervisor.h"
#include "learner/window_rms.h"

namespace neurodmc::learner {

/// One warning of the learning watch: a bit of a LearningWarnings set. The values are those
/// of ControllerStatus.learning_warnings on the wire (idl/controller_status.idl).
enum LearningWarning : std::uint32_t {
  /// The network's output O_j = U_n,j / output_scale_j sat at its bound (|O_j| ≥ `bound`)
  /// for more than `bound_share` of a window's samples, for some MV j: output_scale_j is too
  /// small for the feedforward the plant needs (U_n,j cannot exceed output_scale_j).
  kOutputAtBound = 1u << 0,
  /// Learning makes control worse: for `worsen_windows` windows in a row, the window's RMS
  /// tracking error (r − y) / cv_scale was above `worsen_factor` × the first learning
  /// window's, or the RMS of ΔU_d / output_scale rose above `training_rise_factor` × the
  /// window before's while an output sat at its bound.
  kLearningWorsens = 1u << 1,
};
/// A set of LearningWarning bits (0: none).
using LearningWarnings = std::uint32_t;
/// Every warning, in bit order.
inline constexpr LearningWarning kAllLearningWarnings[] = {kOutputAtBound, kLearningWorsens};

/// A stable name for logs, status and summaries: "output_at_bound", "learning_worsens".
const char* ToString(LearningWarning warning);

/// The settings of the learning watch (learner/SUPERVISOR.md, "The learning watch"). It
/// warns; it never acts. Its bounds are softer than the supervisor's, so that it speaks
/// before the supervisor rolls back, and about what the supervisor does not judge (a
/// saturated output).
struct WatchSettings {
  bool enabled = true;  ///< false: Observe() does nothing and never warns.
  /// Samples with learning on per window, ≥ 2; 0: the supervisor's window
  /// (ResolveWatchSettings), which is one training cycle in a scenario that has one.
  int window = 0;

  /// kOutputAtBound: |O_j| ≥ bound counts as at the bound (tanh: 0.95 is 1.83 in its
  /// argument), in (0, 1); more than bound_share of a window's samples raise it, in [0, 1).
  double bound = 0.95;
  double bound_share = 0.5;

  /// kLearningWorsens: a window is worse when its RMS of (r − y) / cv_scale exceeds
  /// worsen_factor · max(reference, tracking_rms_floor) (> 1), or when, with an output at its
  /// bound, its RMS of ΔU_d / output_scale exceeds training_rise_factor · the previous
  /// window's (≥ 1). worsen_windows such windows in a row (≥ 1) raise it.
  double worsen_factor = 1.2;
  double training_rise_factor = 1.1;
  int worsen_windows = 2;
  /// The reference: this RMS when > 0, else that of the first window after the (re)start (the
  /// network as it was when learning started); 0 here takes the supervisor's setting
  /// (ResolveWatchSettings).
  double tracking_reference = 0.0;
  double tracking_rms_floor = 1e-3;  ///< ≥ 0, in cv_scale units: a quiet first window.
  /// One per CV, > 0, as the supervisor's; empty: the supervisor's (ResolveWatchSettings),
  /// else 1 per CV.
  Eigen::VectorXd cv_scale;
};

/// @p watch with what it leaves to the supervisor filled from @p supervisor: a window of 0,
/// an empty cv_scale and a tracking_reference of 0 take the supervisor's, so that both judge
/// the same windows of the same errors.
WatchSettings ResolveWatchSettings(WatchSettings watch, const SupervisorSettings& supervisor);

/// What the caller hands the watch each sample, after the learner's step (and the
/// supervisor's). Viewed, not copied: pass vectors, not expressions (see SupervisorSample).
struct WatchSample {
  /// O(k) = U_n(k) / output_scale, the network's output in tanh units, one per MV.
  Eigen::Ref<const Eigen::VectorXd> network_output;
  /// ΔU_d(k) / output_scale, what the learner was trained on, one per MV.
  Eigen::Ref<const Eigen::VectorXd> training_error;
  /// r(k) − y(k) in deviation units, one per CV (the watch applies cv_scale).
  Eigen::Ref<const Eigen::VectorXd> tracking_error;
  /// Whether the network learned at this sample. Only such samples make up windows.
  bool learning = false;
};

/// What changed at one sample: the warnings that started and those that cleared.
struct WatchEvents {
  LearningWarnings raised = 0;
  LearningWarnings cleared = 0;
  bool any() const { return (raised | cleared) != 0; }
};

/// Watches online learning and warns when the network sits at its output bound or learning
/// makes control worse (learner/SUPERVISOR.md, "The learning watch").
///
/// Samples with learning on make up windows of `window` consecutive samples (a sample
/// without learning drops the partial window). At the end of each window it judges: per MV,
/// the share of the window's samples with |O_j| ≥ bound; the window's RMS tracking error
/// against the reference; the window's RMS of ΔU_d / output_scale against the previous
/// window's. A warning is in force from the window that raised it until a window in which
/// its condition is gone; `window` samples in a row without learning clear every warning
/// (the learning they were about has stopped). The caller logs WatchEvents, so a warning is
/// said once when it starts and once when it clears.
///
/// Real-time safe after construction: Observe() and Restart() neither allocate nor throw
/// (sizes that do not fit abort, as a programming error). Describe*() allocate (for a log).
class LearningWatch {
 public:
  /// @throws std::invalid_argument on a setting out of range (the message names it, with
  /// window 0 unresolved: see ResolveWatchSettings), a cv_scale not of num_cvs entries, or
  /// num_mvs, num_cvs < 1.
  LearningWatch(int num_mvs, int num_cvs, WatchSettings settings);

  /// One sample; returns the warnings raised and cleared by it.
  WatchEvents Observe(const WatchSample& sample);

  /// Starts the windows and the reference again (new weights, the operator resumed learning).
  /// The warnings in force stay until the next window judges them; the counts stay.
  void Restart();

  /// The warnings in force.
  LearningWarnings warnings() const { return warnings_; }
  bool active(LearningWarning warning) const { return (warnings_ & warning) != 0; }
  /// Per MV: whether its output sat at its bound in the last window judged (all false once
  /// kOutputAtBound cleared).
  const Eigen::Array<bool, Eigen::Dynamic, 1>& at_bound() const { return at_bound_; }
  /// Per MV: the share of the last judged window's samples at the bound, in [0, 1].
  const Eigen::VectorXd& bound_share() const { return bound_share_; }
  /// Per MV: whether it was ever at its bound in a window that raised or kept kOutputAtBound.
  const Eigen::Array<bool, Eigen::Dynamic, 1>& ever_at_bound() const { return ever_at_bound_; }
  /// The samples observed while @p warning was in force, since construction.
  std::uint64_t active_samples(LearningWarning warning) const;

  const WatchSettings& settings() const { return settings_; }
  int num_mvs() const { return num_mvs_; }
  /// Full windows since the (re)start.
  int windows() const { return windows_; }
  /// The tracking reference in use (before the floor); 0 until the first window gave it.
  double tracking_reference() const { return reference_; }
  /// The last judged window's RMS of (r − y) / cv_scale, and of ΔU_d / output_scale.
  double last_tracking_rms() const { return last_tracking_rms_; }
  double last_training_rms() const { return last_training_rms_; }
  /// The RMS of ΔU_d / output_scale of the window before the last one (0: none).
  double previous_training_rms() const { return previous_training_rms_; }
  /// Worse windows in a row, up to the last judged one.
  int worse_windows() const { return worse_windows_; }
  /// Why the last window was worse: its tracking error, its rising ΔU_d at the bound.
  bool last_tracking_worse() const { return last_tracking_worse_; }
  bool last_training_rose() const { return last_training_rose_; }

  /// One sentence for the log when @p warning starts: what was seen, with the numbers, and
  /// what to do. @p mv_names (one per MV, or empty: "1", "2", ...) and @p output_scale (one
  /// per MV) name the MVs at their bound and their scales. Allocates.
  std::string Describe(LearningWarning warning, const std::vector<std::string>& mv_names,
                       const Eigen::VectorXd& output_scale) const;
  /// One sentence for the log when @p warning clears. Allocates.
  std::string DescribeClear(LearningWarning warning) const;
  /// What the window under way saw at the bound so far, for a log line that explains a stop
  /// before the window's end (a supervisor's rollback): the MVs whose output reached its
  /// bound, on how many of its samples; empty when none did. Allocates.
  std::string DescribeWindowSoFar(const std::vector<std::string>& mv_names,
                                  const Eigen::VectorXd& output_scale) const;
  /// Samples in the window under way.
  int window_samples() const { return training_.samples(); }

 private:
  WatchEvents EndWindow();
  WatchEvents Set(LearningWarnings warnings);
  void ClearWindow();

  WatchSettings settings_;
  int num_mvs_;
  int num_cvs_;
  // The window under way.
  WindowRms training_;
  WindowRms tracking_;
  Eigen::VectorXi at_bound_samples_;  // per MV, samples with |O_j| ≥ bound
  int idle_samples_ = 0;              // samples without learning in a row

  // What the windows judged.
  int windows_ = 0;
  double reference_ = 0.0;
  bool has_reference_ = false;
  double last_tracking_rms_ = 0.0;
  double last_training_rms_ = 0.0;
  double previous_training_rms_ = 0.0;
  bool has_previous_training_ = false;
  bool last_tracking_worse_ = false;
  bool last_training_rose_ = false;
  int worse_windows_ = 0;
  Eigen::VectorXd bound_share_;
  Eigen::Array<bool, Eigen::Dynamic, 1> at_bound_;
  Eigen::Array<bool, Eigen::Dynamic, 1> ever_at_bound_;

  LearningWarnings warnings_ = 0;
  std::uint64_t active_samples_[std::size(kAllLearningWarnings)] = {};  // per warning, in order
};

}  // namespace neurodmc::learner
