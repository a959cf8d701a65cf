#include "controller/app/controller_node.h"

namespace neurodmc::controller {

const char* ToString(Rejection rejection) {
  switch (rejection) {
    case Rejection::kNone: return "accepted";
    case Rejection::kWrongLength: return "wrong vector length";
    case Rejection::kNonFinite: return "NaN or infinity";
    case Rejection::kDuplicate: return "duplicate sequence number";
    case Rejection::kOutOfOrder: return "out-of-order sequence number";
    case Rejection::kSuperseded: return "superseded before its disturbance arrived";
  }
  return "unknown";
}

ControllerNode::ControllerNode(NeuralDmc controller, bool learning)
    : controller_(std::move(controller)),
      learning_(learning),
      ny_(controller_.dmc().num_outputs()),
      nu_(controller_.dmc().num_inputs()),
      nd_(controller_.dmc().num_disturbances()),
      setpoint_(Eigen::VectorXd::Zero(ny_)),
      measurement_(Eigen::VectorXd::Zero(ny_)),
      disturbance_(Eigen::VectorXd::Zero(nd_)),
      action_(controller_.MakeAction()) {}

bool ControllerNode::OnSetPoint(const Eigen::Ref<const Eigen::VectorXd>& values) {
  if (values.size() != ny_ || !values.allFinite()) return false;
  setpoint_ = values;
  return true;
}

std::optional<NodeOutput> ControllerNode::OnDisturbance(
    std::uint64_t sequence_number, const Eigen::Ref<const Eigen::VectorXd>& values) {
  if (values.size() != nd_ || !values.allFinite()) {
    // A bad disturbance makes its measurement unusable too, whichever comes first.
    const Rejection why = values.size() != nd_ ? Rejection::kWrongLength : Rejection::kNonFinite;
    if (pending_measurement_ && *pending_measurement_ == sequence_number) {
      pending_measurement_.reset();
      return Reject(sequence_number, pending_sample_time_, why, true);
    }
    bad_disturbance_ = std::make_pair(sequence_number, why);
    return std::nullopt;
  }
  disturbance_ = values;
  disturbance_sequence_ = sequence_number;
  if (pending_measurement_ && *pending_measurement_ == sequence_number) {
    pending_measurement_.reset();
    return Step(sequence_number, pending_sample_time_);
  }
  return std::nullopt;
}

std::optional<NodeOutput> ControllerNode::OnMeasurement(
    std::uint64_t sequence_number, double sample_time,
    const Eigen::Ref<const Eigen::VectorXd>& values) {
  if (last_used_ && sequence_number == *last_used_) {
    // Answer it again with the same control: a plant that re-offers a sample lost the
    // answer. It is not used twice.
    return Reject(sequence_number, sample_time, Rejection::kDuplicate, true);
  }
  if (last_used_ && sequence_number < *last_used_) {
    return Reject(sequence_number, sample_time, Rejection::kOutOfOrder, false);
  }
  if (values.size() != ny_) {
    return Reject(sequence_number, sample_time, Rejection::kWrongLength, true);
  }
  if (!values.allFinite()) return Reject(sequence_number, sample_time, Rejection::kNonFinite, true);
  measurement_ = values;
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

NodeOutput ControllerNode::Step(std::uint64_t sequence_number, double sample_time) {
  NodeOutput out;
  out.sequence_number = sequence_number;
  out.sample_time = sample_time;
  out.setpoint = &setpoint_;
  out.publish_control = true;
  out.action = &action_;
  last_used_ = sequence_number;
  if (!auto_) {  // manual: hold the MVs
    ++counters_.samples;
    return out;
  }
  if (controller_.Step(measurement_, disturbance_, setpoint_, learning_, &action_) !=
      DmcStatus::kOk) {
    return Reject(sequence_number, sample_time, Rejection::kNonFinite, true);
  }
  out.stepped = true;
  ++counters_.samples;
  return out;
}

NodeOutput ControllerNode::Reject(std::uint64_t sequence_number, double sample_time,
                                  Rejection why, bool publish_control) {
  ++counters_.rejected;
  NodeOutput out;
  out.sequence_number = sequence_number;
  out.sample_time = sample_time;
  out.rejection = why;
  out.publish_control = publish_control;
  out.action = &action_;  // the held MVs
  out.setpoint = &setpoint_;
  return out;
}

}  // namespace neurodmc::controller
