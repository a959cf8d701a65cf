#include "controller/controller_node.h"

#include <cmath>
#include <stdexcept>

namespace neurodmc::controller {

ControllerNode::ControllerNode(NeuralDmc controller, bool learning, OperatingPoint point,
                               ValidRanges ranges, BadValuePolicy bad_values)
    : controller_(std::move(controller)),
      learning_(learning),
      ny_(controller_.dmc().num_outputs()),
      nu_(controller_.dmc().num_inputs()),
      nd_(controller_.dmc().num_disturbances()),
      point_(point.outputs.size() == 0 && point.inputs.size() == 0 && point.disturbances.size() == 0
                 ? OperatingPoint::Zero(ny_, nu_, nd_)
                 : std::move(point)),
      ranges_(std::move(ranges)),
      bad_(Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(ny_, false)),
      judged_(Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(ny_, false)),
      target_deviation_(Eigen::VectorXd::Zero(ny_)),
      outputs_known_(!point_.capture_outputs),
      disturbances_known_(!point_.capture_disturbances),
      setpoint_(point_.outputs),
      setpoint_deviation_(Eigen::VectorXd::Zero(ny_)),
      u_(point_.inputs),
      measurement_(Eigen::VectorXd::Zero(ny_)),
      disturbance_(Eigen::VectorXd::Zero(nd_)),
      applied_(Eigen::VectorXd::Zero(nu_)),
      correction_(Eigen::VectorXd::Zero(nu_)),
      candidate_(Eigen::VectorXd::Zero(nu_)),
      in_force_(point_.inputs),
      step_(controller_.MakeControlStep()) {
  if (point_.outputs.size() != ny_ || point_.inputs.size() != nu_ ||
      point_.disturbances.size() != nd_) {
    throw std::invalid_argument("the operating point does not fit the controller's sizes");
  }
  controller_.mutable_dmc().PrepareControlLoss();
  if (!bad_values.empty()) {
    const OutputMask droppable = bad_values.Droppable();
    health_ = CvHealth(std::move(bad_values), ny_);
    controller_.mutable_dmc().PrepareDroppedOutputs(droppable);
  }
}

std::optional<Rejection> ControllerNode::JudgeOutputs(
    const Eigen::Ref<const Eigen::VectorXd>& values) {
  const bool ranged = ranges_.output_min.size() == ny_ && ranges_.output_max.size() == ny_;
  std::optional<Rejection> rejection;
  for (int i = 0; i < ny_; ++i) {
    const double v = values[i];
    const bool finite = std::isfinite(v);
    judged_[i] = !finite || (ranged && (v < ranges_.output_min[i] || v > ranges_.output_max[i]));
    if (!judged_[i]) continue;
    const Rejection why = finite ? Rejection::kOutOfRange : Rejection::kNonFinite;
    // A reading the policy does not handle rejects the sample, as does one from which the
    // operating point was to be captured; a NaN is reported before a range.
    if (!health_.Handles(i) || !outputs_known_) {
      if (!rejection || why == Rejection::kNonFinite) rejection = why;
    }
  }
  return rejection;
}

bool ControllerNode::OnSetPoint(const Eigen::Ref<const Eigen::VectorXd>& values) {
  if (values.size() != ny_ || !values.allFinite()) return false;
  setpoint_absolute_ = values;
  return true;
}

std::optional<NodeOutput> ControllerNode::OnDisturbance(
    std::uint64_t sequence_number, const Eigen::Ref<const Eigen::VectorXd>& values) {
  const bool in_range =
      ValidRanges::Within(values, ranges_.disturbance_min, ranges_.disturbance_max);
  if (values.size() != nd_ || !values.allFinite() || !in_range) {
    // A bad disturbance makes its measurement unusable too, whichever comes first.
    const Rejection why = values.size() != nd_  ? Rejection::kWrongLength
                          : !values.allFinite() ? Rejection::kNonFinite
                                                : Rejection::kOutOfRange;
    if (pending_measurement_ && *pending_measurement_ == sequence_number) {
      pending_measurement_.reset();
      return Reject(sequence_number, pending_sample_time_, why, true);
    }
    bad_disturbance_ = std::make_pair(sequence_number, why);
    return std::nullopt;
  }
  // A disturbance older than one kept or used (overtaken on the way, or sent again late)
  // would replace the newer one that its measurement is about to pair with. Sample 0 is
  // kept: it may begin a restarted plant's new run (see OnMeasurement).
  if (sequence_number != 0 &&
      ((disturbance_sequence_ && sequence_number < *disturbance_sequence_) ||
       (last_used_ && sequence_number < *last_used_))) {
    return std::nullopt;
  }
  if (!disturbances_known_) {
    point_.disturbances = values;  // bumpless: the first disturbance is the operating one
    disturbances_known_ = true;
  }
  disturbance_ = values - point_.disturbances;
  disturbance_sequence_ = sequence_number;
  if (pending_measurement_ && *pending_measurement_ == sequence_number) {
    pending_measurement_.reset();
    return Step(sequence_number, pending_sample_time_);
  }
  return std::nullopt;
}

void ControllerNode::EndRun() {
  health_.Reset();
  zero_offers_ = 0;
  last_used_.reset();
  pending_measurement_.reset();
  disturbance_sequence_.reset();
  bad_disturbance_.reset();
}

namespace {

// Whether two MVs differ by more than round-off: readback from a simulated plant is exact,
// a real final element's may carry the last bits of a conversion.
bool Differs(double a, double b) {
  return std::abs(a - b) > 1e-9 * std::max(1.0, std::max(std::abs(a), std::abs(b)));
}

bool Differs(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (Differs(a[i], b[i])) return true;
  }
  return false;
}

}  // namespace

std::optional<NodeOutput> ControllerNode::OnMeasurement(
    std::uint64_t sequence_number, double sample_time,
    const Eigen::Ref<const Eigen::VectorXd>& values) {
  return OnMeasurement(sequence_number, sample_time, values, Eigen::VectorXd());
}

void ControllerNode::KeepReadback(const Eigen::Ref<const Eigen::VectorXd>& applied_u) {
  applied_known_ = applied_u.size() > 0;
  if (applied_known_) applied_ = applied_u;  // the same length: checked by the caller
}

Readback ControllerNode::ApplyReadback() {
  if (!applied_known_) return Readback::kUnknown;
  if (first_step_) {
    // Nothing was sent yet: the readback is where the plant has been running. It is taken
    // as settled (no move in the record): the outputs already show it.
    if (point_.capture_inputs) point_.inputs = applied_;
    correction_ = applied_ - point_.inputs;
    controller_.mutable_dmc().StartFrom(correction_);
    u_ = applied_;
    in_force_ = applied_;
    return Readback::kAsSent;
  }
  const Readback verdict = !Differs(applied_, u_)          ? Readback::kAsSent
                           : !Differs(applied_, in_force_) ? Readback::kHeld
                                                           : Readback::kOverridden;
  // Always, even within round-off: the record is then exactly what was applied.
  correction_ = applied_ - u_;
  controller_.mutable_dmc().CorrectLastMove(correction_);
  u_ = applied_;
  in_force_ = applied_;
  if (verdict == Readback::kHeld) ++counters_.held;
  if (verdict == Readback::kOverridden) ++counters_.overridden;
  return verdict;
}

std::optional<NodeOutput> ControllerNode::OnMeasurement(
    std::uint64_t sequence_number, double sample_time,
    const Eigen::Ref<const Eigen::VectorXd>& values,
    const Eigen::Ref<const Eigen::VectorXd>& applied_u) {
  // The sample time is informative but echoed in the answer: a non-finite one would go out
  // on the wire. Rejected as a non-finite value, answered with sample time 0.
  if (!std::isfinite(sample_time)) return Reject(sequence_number, 0.0, Rejection::kNonFinite, true);
  // A plant restarted without ending its run (killed) starts again at sample 0 and re-offers
  // it until answered. Once is an old sample; offered again with no sample used between, it
  // is a new run (a writer's history holds sample 0 once). The disturbance 0 of this offer
  // came just before it and is kept.
  if (sequence_number == 0 && last_used_ && *last_used_ > 0 && ++zero_offers_ >= 2) {
    const std::optional<std::uint64_t> kept = disturbance_sequence_;
    EndRun();
    if (kept && *kept == 0) disturbance_sequence_ = kept;
    ++new_runs_;
  }
  if (last_used_ && sequence_number == *last_used_) {
    // Answer it again with the same control: a plant that re-offers a sample lost the
    // answer. It is not used twice, and not counted as rejected: re-offering is the
    // contract's handshake (idl/README.md), not a bad sample, and how often it happens
    // depends only on how fast discovery was.
    return Reject(sequence_number, sample_time, Rejection::kDuplicate, true, /*counted=*/false);
  }
  // Older than the last one used, or than the one waiting for its disturbance (overtaken on
  // the way): it must not take the newer one's place.
  if ((last_used_ && sequence_number < *last_used_) ||
      (pending_measurement_ && sequence_number < *pending_measurement_)) {
    return Reject(sequence_number, sample_time, Rejection::kOutOfOrder, false);
  }
  if (values.size() != ny_) {
    return Reject(sequence_number, sample_time, Rejection::kWrongLength, true);
  }
  if (const std::optional<Rejection> why = JudgeOutputs(values)) {
    return Reject(sequence_number, sample_time, *why, true);
  }
  if (applied_u.size() != 0 && applied_u.size() != nu_) {
    return Reject(sequence_number, sample_time, Rejection::kWrongLength, true);
  }
  if (!applied_u.allFinite()) {
    return Reject(sequence_number, sample_time, Rejection::kNonFinite, true);
  }
  if (point_.capture_inputs && first_step_ && applied_u.size() == 0) {
    return Reject(sequence_number, sample_time, Rejection::kNoReadback, true);
  }
  if (!outputs_known_) {
    point_.outputs = values;  // bumpless: the first measurement is the operating one
    outputs_known_ = true;
  }
  measurement_ = values - point_.outputs;
  bad_ = judged_;  // kept with the measurement: a rejected one does not touch a waiting one
  for (int i = 0; i < ny_; ++i) {
    if (bad_[i]) measurement_[i] = 0.0;  // predicted instead (BAD_VALUES.md)
  }
  KeepReadback(applied_u);
  std::optional<NodeOutput> superseded;
  // The same sample offered again (a plant re-offers what was not answered) replaces the
  // waiting one; only a newer one supersedes it.
  if (pending_measurement_ && *pending_measurement_ != sequence_number) {
    superseded = Reject(*pending_measurement_, pending_sample_time_, Rejection::kSuperseded, false);
    pending_measurement_.reset();
  }
  if (bad_disturbance_ && bad_disturbance_->first == sequence_number) {
    return Reject(sequence_number, sample_time, bad_disturbance_->second, true);
  }
  if (nd_ == 0 || (disturbance_sequence_ && *disturbance_sequence_ == sequence_number)) {
    return Step(sequence_number, sample_time);
  }
  pending_measurement_ = sequence_number;
  pending_sample_time_ = sample_time;
  return superseded;
}

NodeOutput ControllerNode::StepOn(std::uint64_t sequence_number, double sample_time,
                                  const Eigen::Ref<const Eigen::VectorXd>& measurement,
                                  const Eigen::Ref<const Eigen::VectorXd>& disturbance) {
  if (!std::isfinite(sample_time)) return Reject(sequence_number, 0.0, Rejection::kNonFinite, true);
  if (measurement.size() != ny_ || disturbance.size() != nd_) {
    return Reject(sequence_number, sample_time, Rejection::kWrongLength, true);
  }
  if (!disturbance.allFinite())
    return Reject(sequence_number, sample_time, Rejection::kNonFinite, true);
  if (const std::optional<Rejection> why = JudgeOutputs(measurement)) {
    return Reject(sequence_number, sample_time, *why, true);
  }
  if (!ValidRanges::Within(disturbance, ranges_.disturbance_min, ranges_.disturbance_max)) {
    return Reject(sequence_number, sample_time, Rejection::kOutOfRange, true);
  }
  if (!outputs_known_) {
    point_.outputs = measurement;
    outputs_known_ = true;
  }
  if (!disturbances_known_) {
    point_.disturbances = disturbance;
    disturbances_known_ = true;
  }
  measurement_ = measurement - point_.outputs;
  bad_ = judged_;  // kept with the measurement: a rejected one does not touch a waiting one
  for (int i = 0; i < ny_; ++i) {
    if (bad_[i]) measurement_[i] = 0.0;  // predicted instead (BAD_VALUES.md)
  }
  disturbance_ = disturbance - point_.disturbances;
  KeepReadback(Eigen::VectorXd());  // clocked mode does not use readback (idl/README.md)
  return Step(sequence_number, sample_time, /*clocked=*/true);
}

NodeOutput ControllerNode::Hold(std::uint64_t sequence_number, double sample_time, Rejection why) {
  ++counters_.late;
  return Reject(sequence_number, sample_time, why, true);
}

NodeOutput ControllerNode::Step(std::uint64_t sequence_number, double sample_time, bool clocked) {
  NodeOutput out;
  out.sequence_number = sequence_number;
  out.sample_time = sample_time;
  out.publish_control = true;
  out.step = &step_;
  out.u = &u_;
  // Samples between the last one used and this never came (lost, or overtaken on the way).
  const std::uint64_t skipped = !clocked && last_used_ && sequence_number > *last_used_ + 1
                                    ? sequence_number - *last_used_ - 1
                                    : 0;
  last_used_ = sequence_number;
  zero_offers_ = 0;
  if (setpoint_absolute_) {
    setpoint_ = *setpoint_absolute_;
    setpoint_deviation_ = setpoint_ - point_.outputs;
  } else {
    setpoint_ = point_.outputs;
    setpoint_deviation_.setZero();
  }
  out.setpoint = &setpoint_;
  const bool sent_before = !first_step_;
  last_readback_ = ApplyReadback();
  out.readback = last_readback_;
  first_step_ = false;
  if (sent_before) control_loss_.Add(last_readback_ == Readback::kHeld);
  if (skipped > 0) {
    // The plant ran those samples on the MVs it held (no control was sent for them): the
    // DMC's record passes them with no move, so that its prediction keeps the plant's time.
    // Beyond the model horizon a free response with no move changes no more.
    skipped_samples_ += skipped;
    const std::uint64_t idle = std::min<std::uint64_t>(
        skipped, static_cast<std::uint64_t>(controller_.dmc().model_horizon()));
    for (std::uint64_t i = 0; i < idle; ++i) control_loss_.Add(true);
    for (std::uint64_t i = 0; i < idle; ++i) {
      if (controller_.mutable_dmc().Idle(disturbance_) != DmcStatus::kOk) {
        return Reject(sequence_number, sample_time, Rejection::kNonFinite, true);
      }
    }
    // ΔU_d of this sample answers samples the controller did not see: not a target.
    last_move_trusted_ = false;
  }
  if (health_.enabled()) health_.Update(bad_, measurement_);
  if (auto_ && health_.shed()) {
    // SHED (BAD_VALUES.md): the controller holds the MVs it sent, so time passes in the
    // DMC's record with no move (with readback, the record follows what was applied).
    if (controller_.mutable_dmc().Idle(disturbance_) != DmcStatus::kOk) {
      return Reject(sequence_number, sample_time, Rejection::kNonFinite, true);
    }
    last_move_trusted_ = false;
    ++counters_.samples;
    return out;
  }
  if (!auto_) {
    // Manual: send the MVs held. With readback the DMC's record follows what the operator
    // applied (time passes in it with no move of its own): the return to auto is bumpless.
    if (applied_known_ && controller_.mutable_dmc().Idle(disturbance_) != DmcStatus::kOk) {
      return Reject(sequence_number, sample_time, Rejection::kNonFinite, true);
    }
    last_move_trusted_ = false;
    ++counters_.samples;
    return out;
  }
  // ΔU_d is a target only when the move before it was applied as sent (NOTES.md): after a
  // held or overridden control, or a sample in manual, this one is not learned from.
  const bool trusted = last_readback_ == Readback::kUnknown || last_readback_ == Readback::kAsSent;
  bool learn = learning_ && trusted && (last_move_trusted_ || counters_.samples == 0);
  if (health_.enabled()) {
    // PRED and DROP: the predicted CVs' d̂ held, the dropped ones out of the moves; a CV that
    // came back works towards a ramped set point. ΔU_d is then not the disturbance's alone:
    // learning pauses.
    Dmc& dmc = controller_.mutable_dmc();
    (void)dmc.SetOutputStates(health_.predicted(), health_.dropped());
    // The CVs without a good reading as the model predicts them (what the DMC uses for them;
    // the supervisor and the watch see the same).
    for (int i = 0; i < ny_; ++i) {
      if (bad_[i]) measurement_[i] = dmc.free_response()[i] + dmc.last_disturbance_estimate()[i];
    }
    target_deviation_ = setpoint_deviation_;
    health_.RampSetpoint(target_deviation_, &setpoint_deviation_);
    setpoint_ = point_.outputs + setpoint_deviation_;
    learn = learn && !health_.degraded();
  }
  // The limits are absolute; the point may have been captured since the last step.
  controller_.mutable_dmc().SetLimitOrigin(point_.inputs, point_.outputs);
  controller_.mutable_dmc().SetControlLoss(control_loss_.share());
  if (controller_.Step(measurement_, disturbance_, setpoint_deviation_, learn, &step_) !=
      DmcStatus::kOk) {
    return Reject(sequence_number, sample_time, Rejection::kNonFinite, true);
  }
  if (step_.dmc.constrained) ++counters_.constrained;
  if (step_.dmc.qp_failed) ++counters_.qp_failures;
  candidate_ = point_.inputs + step_.u;
  if (candidate_.allFinite() && controller_.dmc().tuning().limits.Admits(candidate_)) {
    u_ = candidate_;
  } else {
    Guard();
  }
  if (step_.rollback) ++counters_.rollbacks;
  last_move_trusted_ = true;
  out.stepped = true;
  ++counters_.samples;
  return out;
}

void ControllerNode::Guard() {
  // The last guard: a control that is not finite or outside the MV limits is never sent; the
  // MVs stay as they were, and the DMC's record is told so (the move it made was not).
  ++counters_.guarded;
  if (!step_.u_network.allFinite()) step_.u_network.setZero();  // the network's part is lost
  correction_ = u_ - point_.inputs - step_.dmc.u_dmc - step_.u_network;
  if (!controller_.mutable_dmc().CorrectLastMove(correction_)) {
    correction_ = u_ - point_.inputs - step_.u_network;  // a record gone non-finite: restart it
    controller_.mutable_dmc().StartFrom(correction_);
  }
  step_.dmc.u_dmc = controller_.dmc().u_dmc();
  step_.u = u_ - point_.inputs;
  // The status reports the split of the move that was not made: a part that overflowed
  // (readings far past any valid range) is reported as no move, so that nothing non-finite
  // goes out (found by tests/fuzz). `guarded` says it happened.
  for (Eigen::VectorXd* part : {&step_.dmc.delta_u_model, &step_.dmc.delta_u_disturbance,
                                &step_.dmc.delta_u_total, &step_.dmc.disturbance_estimate}) {
    *part = part->unaryExpr([](double v) { return std::isfinite(v) ? v : 0.0; });
  }
}

NodeMemory ControllerNode::memory() const {
  NodeMemory memory;
  memory.dmc = controller_.dmc().memory();
  if (controller_.has_learner()) memory.learner = controller_.learner().memory();
  memory.u = u_;
  memory.in_force = in_force_;
  memory.u_network = step_.u_network;
  memory.point = point_;
  memory.point.capture_outputs = !outputs_known_;
  memory.point.capture_disturbances = !disturbances_known_;
  memory.point.capture_inputs = point_.capture_inputs && first_step_;
  memory.setpoint = setpoint_absolute_;
  memory.last_used = last_used_;
  memory.first_step = first_step_;
  memory.last_move_trusted = last_move_trusted_;
  memory.automatic = auto_;
  memory.learning = learning_;
  memory.counters = counters_;
  memory.control_loss = control_loss_.share();
  return memory;
}

void ControllerNode::Restore(const NodeMemory& memory) {
  const OperatingPoint& p = memory.point;
  if (memory.u.size() != nu_ || memory.in_force.size() != nu_ || memory.u_network.size() != nu_ ||
      p.outputs.size() != ny_ || p.inputs.size() != nu_ || p.disturbances.size() != nd_ ||
      (memory.setpoint && memory.setpoint->size() != ny_) ||
      memory.learner.has_value() != controller_.has_learner()) {
    throw std::invalid_argument("the checkpoint's state does not fit this controller's sizes");
  }
  // The parts that check themselves first, so that a misfit changes nothing.
  Dmc& dmc = controller_.mutable_dmc();
  const DmcMemory before = dmc.memory();
  dmc.Restore(memory.dmc);
  if (memory.learner) {
    try {
      controller_.mutable_learner().Restore(*memory.learner);
    } catch (...) {
      dmc.Restore(before);
      throw;
    }
  }
  u_ = memory.u;
  in_force_ = memory.in_force;
  step_.u_network = memory.u_network;
  step_.dmc.u_dmc = memory.dmc.u_dmc;
  step_.u = u_ - p.inputs;
  point_ = p;
  outputs_known_ = !p.capture_outputs;
  disturbances_known_ = !p.capture_disturbances;
  setpoint_absolute_ = memory.setpoint;
  last_used_ = memory.last_used;
  first_step_ = memory.first_step;
  last_move_trusted_ = memory.last_move_trusted;
  auto_ = memory.automatic;
  learning_ = memory.learning;
  counters_ = memory.counters;
  control_loss_.Restore(memory.control_loss);
  health_.Reset();
  pending_measurement_.reset();
  disturbance_sequence_.reset();
  bad_disturbance_.reset();
}

NodeOutput ControllerNode::Reject(std::uint64_t sequence_number, double sample_time, Rejection why,
                                  bool publish_control, bool counted) {
  if (counted) ++counters_.rejected;
  NodeOutput out;
  out.sequence_number = sequence_number;
  out.sample_time = sample_time;
  out.rejection = why;
  out.publish_control = publish_control;
  out.step = &step_;  // the held MVs
  out.u = &u_;
  out.setpoint = &setpoint_;
  return out;
}

}  // namespace neurodmc::controller
