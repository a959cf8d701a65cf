#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "controller/control_loss_estimate.h"
#include "controller/cv_health.h"
#include "controller/neural_dmc.h"
#include "controller/operating_point.h"
#include "controller/rejection.h"
#include "controller/valid_ranges.h"
#include "learner/disturbance_error_learner.h"

namespace neurodmc::controller {

/// What the readback of one sample said about the last control sent.
enum class Readback {
  kUnknown,     ///< the sample carried no applied MVs: what was sent is assumed applied
  kAsSent,      ///< the applied MVs are what was sent
  kHeld,        ///< the MVs in force before the last control stayed (late or lost)
  kOverridden,  ///< something else was applied (clipped, rate-limited, manual)
};

/// What the node decided for one measurement.
struct NodeOutput {
  std::uint64_t sequence_number = 0;
  double sample_time = 0.0;
  bool publish_control = false;  ///< false for duplicates and out-of-order samples
  bool stepped = false;          ///< the DMC (and the learner) ran
  Rejection rejection = Rejection::kNone;
  const ControlStep* step = nullptr;   ///< valid until the next call (deviations)
  const Eigen::VectorXd* u = nullptr;  ///< the absolute MVs to send (held ones on a rejection)
  const Eigen::VectorXd* setpoint = nullptr;  ///< the absolute set point the step used
  Readback readback = Readback::kUnknown;     ///< what the sample's readback said
};

/// Counters every status reports.
struct NodeCounters {
  std::uint64_t samples = 0;   ///< measurements used: stepped in auto, held in manual
  std::uint64_t rejected = 0;  ///< measurements (or clocked ticks) that were not, but for
                               ///< re-offers of the last used sample (answered again)
  std::uint64_t late = 0;      ///< clocked ticks held because an input was missing or stale
  /// Readback: samples whose applied MVs were those in force before the last control (it
  /// came late or was lost), and samples whose applied MVs differ from what was sent in any
  /// other way (clipped, rate-limited, an operator's value).
  std::uint64_t held = 0;
  std::uint64_t overridden = 0;
  std::uint64_t rollbacks = 0;    ///< the learning supervisor rolled the weights back
  std::uint64_t constrained = 0;  ///< samples whose move a limit shaped
  std::uint64_t qp_failures = 0;  ///< samples whose constrained problem was not solved
  std::uint64_t guarded = 0;      ///< controls the last guard held (non-finite, outside limits)
};

/// What a ControllerNode remembers between samples, for a checkpoint from which a restarted
/// controller goes on exactly where this one was (bumpless restart): the DMC's record, the
/// learner's history (the weights are saved apart, as a weight file), the MVs sent and in
/// force, the operating point with what was captured, the set point, the last sample used,
/// the mode and the counters.
struct NodeMemory {
  DmcMemory dmc;
  std::optional<learner::LearnerMemory> learner;  ///< none without a network
  Eigen::VectorXd u;                              ///< absolute MVs last sent
  Eigen::VectorXd in_force;                       ///< absolute MVs in force before them
  Eigen::VectorXd u_network;                ///< U_n of the last step (what a re-answer sends again)
  OperatingPoint point;                     ///< capture flags cleared for what was captured
  std::optional<Eigen::VectorXd> setpoint;  ///< the absolute set point received, if any
  std::optional<std::uint64_t> last_used;   ///< the last sequence number used
  bool first_step = true;
  bool last_move_trusted = false;
  bool automatic = true;
  bool learning = false;
  NodeCounters counters;
  /// ControllerNode::control_loss() (not in the checkpoint file: a restarted controller
  /// sees the loss again within about ControlLossEstimate::kSamples samples).
  double control_loss = 0.0;
};

/// One loop's controller without the transport: pairs each measurement with the disturbance
/// of the same sequence number, rejects what it cannot use, runs the DMC + network, and
/// holds the MVs when it must. Not thread-safe: the caller serialises. After construction
/// its per-sample calls allocate nothing (real-time safe).
///
/// Everything it takes and gives is absolute (engineering units, as on the wire); the DMC
/// and the network work in deviations from the operating point. Until a set point comes,
/// the set point is the operating point's outputs (captured ones: hold where the plant is).
class ControllerNode {
 public:
  /// @p point: the operating point; an empty one means all zeros (the wire carries deviations).
  /// @p ranges: the readings accepted (empty: any finite one). @p bad_values: what a bad
  /// CV reading (non-finite or outside its range) does (controller/BAD_VALUES.md): for a CV
  /// it handles, the sample is used with that CV predicted, then dropped or shed; empty (or
  /// for the CVs it leaves out) such a reading rejects the sample.
  /// @throws std::invalid_argument on a bad_values policy that does not fit.
  ControllerNode(NeuralDmc controller, bool learning, OperatingPoint point = {},
                 ValidRanges ranges = {}, BadValuePolicy bad_values = {});

  /// The latest absolute set point; false (and ignored) on a wrong length or a non-finite value.
  bool OnSetPoint(const Eigen::Ref<const Eigen::VectorXd>& values);

  /// Disturbance k. Returns a step when measurement k was waiting for it.
  std::optional<NodeOutput> OnDisturbance(std::uint64_t sequence_number,
                                          const Eigen::Ref<const Eigen::VectorXd>& values);

  /// Measurement k. Returns a step (or a rejection) unless it waits for disturbance k.
  /// @p applied_u: the readback, the absolute MVs in force from sample k−1 to k; empty when
  /// the plant does not send it (what was sent is then taken as applied). Before the DMC
  /// computes, its record of past moves takes what was applied (Dmc::CorrectLastMove); a
  /// sample whose readback differs from what was sent is not learned from. Sample 0 offered
  /// twice after later samples were used is a plant restarted without ending its run: a
  /// new run (new_runs()).
  std::optional<NodeOutput> OnMeasurement(std::uint64_t sequence_number, double sample_time,
                                          const Eigen::Ref<const Eigen::VectorXd>& values,
                                          const Eigen::Ref<const Eigen::VectorXd>& applied_u);
  /// Measurement k without readback.
  std::optional<NodeOutput> OnMeasurement(std::uint64_t sequence_number, double sample_time,
                                          const Eigen::Ref<const Eigen::VectorXd>& values);

  /// Clocked mode: steps once on these (absolute) values, whatever their sequence numbers.
  /// @p sequence_number and @p sample_time are the measurement's, echoed in the output.
  NodeOutput StepOn(std::uint64_t sequence_number, double sample_time,
                    const Eigen::Ref<const Eigen::VectorXd>& measurement,
                    const Eigen::Ref<const Eigen::VectorXd>& disturbance);
  /// The plant ended its run: the next run's sequence numbers start again (at 0), so
  /// nothing it sends is taken for a duplicate or an old sample. The network, the DMC's
  /// past moves and the operating point stay.
  void EndRun();
  /// How many times a plant restarted without ending its run: sample 0 offered twice (its
  /// re-offer) after later samples were used begins a new run, as EndRun.
  std::uint64_t new_runs() const { return new_runs_; }
  /// Samples that never reached the controller between two it used (lost or overtaken on
  /// the way): the DMC's record passed them with the MVs held, and the sample after them
  /// was not learned from. Since start; not part of the memory.
  std::uint64_t skipped_samples() const { return skipped_samples_; }
  /// The share of samples whose control did not reach the plant in time, as seen so far
  /// (samples that never came, readback that shows a control held): the DMC plans for it
  /// (Dmc::SetControlLoss), so that a first move held over lost controls does not overshoot.
  double control_loss() const { return control_loss_.share(); }
  /// Clocked mode: a tick that cannot step (@p why: kMissing or kStale) holds the MVs.
  NodeOutput Hold(std::uint64_t sequence_number, double sample_time, Rejection why);

  void set_learning(bool learning) { learning_ = learning; }
  bool learning() const { return learning_; }
  /// After the answer is sent: NeuralDmc::PrepareNextStep() while learning is on.
  void PrepareNextStep() {
    if (learning_) controller_.PrepareNextStep();
  }
  /// In manual the controller sends the MVs it holds and the DMC does not move. With readback
  /// the DMC's record follows the MVs the plant applied (an operator's), and the return to
  /// auto starts from them (bumpless); without, the MVs are held as they were.
  void set_auto(bool automatic) { auto_ = automatic; }
  bool automatic() const { return auto_; }

  const NodeCounters& counters() const { return counters_; }
  /// Each CV's state (GOOD, PRED, DROP, SHED) after the last sample, and its counters.
  const CvHealth& cv_health() const { return health_; }
  const NeuralDmc& controller() const { return controller_; }
  NeuralDmc& mutable_controller() { return controller_; }
  const ControlStep& last_step() const { return step_; }
  /// What the readback of the last stepped sample said.
  Readback last_readback() const { return last_readback_; }
  /// The absolute MVs last sent (the operating point's before the first step).
  const Eigen::VectorXd& u() const { return u_; }
  /// The operating point, with what was captured so far.
  const OperatingPoint& operating_point() const { return point_; }

  /// Everything to go on from here after a restart (see NodeMemory); allocates.
  NodeMemory memory() const;
  /// Goes on from @p memory (a checkpoint of a node of the same sizes). Pairing state (a
  /// measurement waiting for its disturbance) is not restored: the plant re-offers.
  /// @throws std::invalid_argument when it does not fit; then nothing changed.
  void Restore(const NodeMemory& memory);

 private:
  // @p clocked: the sequence numbers are the measurement's, whatever the clock's period (a
  // plant may publish many times a period), so a gap in them is no sample that never came.
  NodeOutput Step(std::uint64_t sequence_number, double sample_time, bool clocked = false);
  // Keeps @p applied_u (or notes that there is none) for the step of this measurement.
  void KeepReadback(const Eigen::Ref<const Eigen::VectorXd>& applied_u);
  // Compares the kept readback with what was sent and corrects the DMC's record.
  Readback ApplyReadback();
  // Marks in judged_ the CVs of @p values without a good reading; returns the rejection when
  // one of them is not handled by the bad-value policy (or the operating point is still to
  // be captured from this reading).
  std::optional<Rejection> JudgeOutputs(const Eigen::Ref<const Eigen::VectorXd>& values);
  // Holds the MVs instead of a control that is not finite or outside the limits.
  void Guard();
  // @p counted: whether it counts in counters().rejected (a re-offer does not).
  NodeOutput Reject(std::uint64_t sequence_number, double sample_time, Rejection why,
                    bool publish_control, bool counted = true);

  NeuralDmc controller_;
  bool learning_;
  bool auto_ = true;
  int ny_, nu_, nd_;
  OperatingPoint point_;
  ValidRanges ranges_;
  CvHealth health_;
  Eigen::Array<bool, Eigen::Dynamic, 1> bad_;     // per CV of the measurement kept: no good reading
  Eigen::Array<bool, Eigen::Dynamic, 1> judged_;  // the same for the measurement being judged
  Eigen::VectorXd target_deviation_;              // the set point before a return ramp
  bool outputs_known_;                            // not waiting for a capture
  bool disturbances_known_;
  std::optional<Eigen::VectorXd> setpoint_absolute_;  // none yet: hold the operating point
  Eigen::VectorXd setpoint_;                          // absolute, as the last step used it
  Eigen::VectorXd setpoint_deviation_;
  Eigen::VectorXd u_;  // absolute MVs
  Eigen::VectorXd measurement_;
  Eigen::VectorXd disturbance_;
  std::optional<std::uint64_t> disturbance_sequence_;
  std::optional<std::uint64_t> pending_measurement_;
  std::optional<std::pair<std::uint64_t, Rejection>> bad_disturbance_;
  double pending_sample_time_ = 0.0;
  std::optional<std::uint64_t> last_used_;
  int zero_offers_ = 0;                // offers of sample 0 since a sample was used (a restart?)
  std::uint64_t new_runs_ = 0;         // runs begun by a restarted plant (see OnMeasurement)
  std::uint64_t skipped_samples_ = 0;  // see skipped_samples()
  ControlLossEstimate control_loss_;   // see control_loss()
  Eigen::VectorXd applied_;            // the readback kept for the step (absolute)
  Eigen::VectorXd correction_;      // applied − sent (preallocated: the step allocates nothing)
  Eigen::VectorXd candidate_;       // the absolute MVs a step computed, before the guard
  bool applied_known_ = false;      // the measurement being stepped carried readback
  Eigen::VectorXd in_force_;        // absolute MVs in force over the interval before the last
  bool first_step_ = true;          // nothing was sent yet: the readback is where the plant is
  bool last_move_trusted_ = false;  // the last sample was an auto step applied as sent
  Readback last_readback_ = Readback::kUnknown;
  ControlStep step_;
  NodeCounters counters_;
};

}  // namespace neurodmc::controller
