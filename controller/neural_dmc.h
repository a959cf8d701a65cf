#pragma once

#include <Eigen/Core>
#include <optional>

#include "controller/dmc.h"
#include "learner/disturbance_error_learner.h"
#include "learner/learning_supervisor.h"
#include "learner/learning_watch.h"

namespace neurodmc::controller {

/// Everything one control step of Fig. 2 produced: the applied U(k) and how it came about
/// (the DMC's moves, the network's feedforward, the learning step).
struct ControlStep {
  Eigen::VectorXd u;            ///< U(k) = U_c(k) + U_n(k), applied to the plant
  Eigen::VectorXd u_network;    ///< U_n(k), the network's feedforward (zero without one)
  DmcMoves dmc;                 ///< U_c(k), ΔU_m, ΔU_d, d̂
  double training_error = 0.0;  ///< ‖ΔU_d / output_scale‖² of the learning step, 0 if none
  bool learning = false;        ///< whether learning was on for this step
  /// The learning supervisor rolled the weights back at this step: U_n above was made again
  /// with the restored weights, and learning is paused from now on. `verdict` says why.
  bool rollback = false;
  learner::SupervisorVerdict verdict;  ///< this step's (kNone unless rollback)
  /// The learning watch's warnings in force after this step (0 without a watch), and the
  /// ones this step raised and cleared (for a log line when one starts and when it clears).
  learner::LearningWarnings warnings = 0;
  learner::WatchEvents watch_events;
  /// Per MV: its network output sat at its bound in the last window judged (kOutputAtBound).
  Eigen::Array<bool, Eigen::Dynamic, 1> at_bound;
};

/// Fig. 2: DMC with a neural network in parallel, learning online by disturbance error
/// learning. Without a learner it is plain DMC (or feedforward DMC, by the tuning).
///
/// With a learner, a learning supervisor (learner/SUPERVISOR.md) watches each step unless
/// its settings say `enabled = false`. When learning makes control worse it rolls the weights
/// back to the last good ones, makes U_n(k) again with them (so no U_n of the bad weights
/// reaches the plant), and pauses learning; the network goes on contributing U_n.
/// ResumeSupervisor() (the operator's LEARNING_ON, new weights) lets it learn again.
///
/// With a learner, a learning watch (learner/SUPERVISOR.md, "The learning watch") also
/// judges each step unless its settings say `enabled = false`: it warns, in
/// ControlStep::warnings, when the network's output O = U_n / output_scale sits at its bound
/// or learning makes control worse; it never acts.
class NeuralDmc {
 public:
  /// @throws std::invalid_argument when the learner's outputs are not one per MV or its
  /// BPP does not take one input per measured disturbance, or on supervisor settings out
  /// of range (LearningSupervisor's or LearningWatch's message). What @p watch leaves to the
  /// supervisor (its window, cv_scale, reference) comes from @p supervisor.
  NeuralDmc(Dmc dmc, std::optional<learner::DisturbanceErrorLearner> learner,
            learner::SupervisorSettings supervisor = {}, learner::WatchSettings watch = {});

  /// One sample: DMC step (Eqs. 9-11), then the learner's step with ΔU_d(k) (Eqs. 12-13,
  /// only when `learn` and the supervisor has not paused learning), the supervisor's check
  /// (a rollback makes U_n(k) again), then U = U_c + U_n. On a bad input nothing changes
  /// and @p step is left as it was. Real-time safe.
  [[nodiscard]] DmcStatus Step(const Eigen::Ref<const Eigen::VectorXd>& y,
                               const Eigen::Ref<const Eigen::VectorXd>& d,
                               const Eigen::Ref<const Eigen::VectorXd>& r, bool learn,
                               ControlStep* step);

  /// Computes ahead, off the answer's path, what the next learning Step() would compute
  /// first (DisturbanceErrorLearner::PrepareNextStep): call it once the control is sent.
  /// Changes no result. Does nothing without a learner or while learning is paused.
  /// Real-time safe.
  void PrepareNextStep() {
    if (learner_ && !learning_paused()) learner_->PrepareNextStep();
  }

  /// A step of the right sizes, all zeros, for Step() to fill (allocates; call it once).
  ControlStep MakeControlStep() const;
  void Reset();

  const Dmc& dmc() const { return dmc_; }
  /// For readback and manual mode (Dmc::CorrectLastMove, Dmc::Idle, Dmc::StartFrom).
  Dmc& mutable_dmc() { return dmc_; }
  bool has_learner() const { return learner_.has_value(); }
  const learner::DisturbanceErrorLearner& learner() const { return *learner_; }
  /// Call ResumeSupervisor() after replacing the weights through it.
  learner::DisturbanceErrorLearner& mutable_learner() { return *learner_; }

  /// The learning supervisor; null without a learner or when disabled.
  const learner::LearningSupervisor* supervisor() const {
    return supervisor_ ? &*supervisor_ : nullptr;
  }
  /// Whether the supervisor paused learning (after a rollback, until ResumeSupervisor()).
  bool learning_paused() const { return supervisor_ && supervisor_->paused(); }
  /// Clears a pause and restarts the supervisor's windows from the current weights, which
  /// become the last good ones (LearningSupervisor::Resume), and the watch's windows and
  /// reference (LearningWatch::Restart). Call it on the operator's LEARNING_ON and after the
  /// weights were loaded or reset. Real-time safe; without a supervisor or watch it does
  /// nothing.
  void ResumeSupervisor();

  /// The learning watch; null without a learner or when disabled.
  const learner::LearningWatch* watch() const { return watch_ ? &*watch_ : nullptr; }
  /// The watch's warnings in force (0 without a watch).
  learner::LearningWarnings learning_warnings() const { return watch_ ? watch_->warnings() : 0; }

 private:
  // After the learner's step: the supervisor's check and, on a rollback, the last good
  // weights and U_n(k) made again with them.
  void Supervise(const Eigen::Ref<const Eigen::VectorXd>& y,
                 const Eigen::Ref<const Eigen::VectorXd>& r, ControlStep* step);
  // Then the watch's judgement, on the U_n(k) that is applied.
  void Watch(const Eigen::Ref<const Eigen::VectorXd>& y, const Eigen::Ref<const Eigen::VectorXd>& r,
             ControlStep* step);

  Dmc dmc_;
  std::optional<learner::DisturbanceErrorLearner> learner_;
  std::optional<learner::LearningSupervisor> supervisor_;
  std::optional<learner::LearningWatch> watch_;
  // Preallocated, so that Step allocates nothing.
  Eigen::VectorXd training_error_;    // ΔU_d / output_scale
  Eigen::VectorXd tracking_error_;    // r − y
  Eigen::VectorXd filtered_error_;    // Γ d̂, what the filtered update descends
  Eigen::VectorXd u_network_before_;  // U_n(k−1), for the constrained move
  Eigen::VectorXd pinned_before_;     // DmcMoves::pinned of the step before
  Eigen::VectorXd target_;            // ΔU_d(k) without the pinned MVs: what is learned
  Eigen::VectorXd network_output_;    // O(k) = U_n(k) / output_scale, for the watch
};

}  // namespace neurodmc::controller
