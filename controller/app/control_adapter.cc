#include "controller/app/control_adapter.h"

#include "idl/learning_warnings.h"
#include "idl/wire_loop_id.h"
#include "idl/wire_vector.h"
#include "learner/learning_watch.h"

namespace neurodmc::controller {

// The wire's bits are the watch's.
static_assert(dds::kOutputAtBoundWarning == learner::kOutputAtBound &&
                  dds::kLearningWorsensWarning == learner::kLearningWorsens,
              "ControllerStatus.learning_warnings carries learner::LearningWarning bits");

void FillControlAction(const LoopReport& report, neurodmc::ControlAction* wire) {
  dds::SetLoopId(report.loop_id, &wire->loop_id());
  wire->sequence_number(report.sequence_number);
  wire->sample_time(report.sample_time);
  wire->u(report.u);  // absolute: operating point + U_c + U_n
  wire->u_dmc(report.u_dmc);
  wire->u_network(report.u_network);
}

void FillControllerStatus(const LoopReport& report, neurodmc::ControllerStatus* wire) {
  dds::SetLoopId(report.loop_id, &wire->loop_id());
  wire->sequence_number(report.sequence_number);
  wire->sample_time(report.sample_time);
  wire->delta_u_model(report.delta_u_model);
  wire->delta_u_disturbance(report.delta_u_disturbance);
  wire->disturbance_estimate(report.disturbance_estimate);
  wire->setpoint(report.setpoint);
  wire->learning(report.learning);
  wire->auto_mode(report.auto_mode);
  wire->accepted(report.accepted);
  wire->training_error(report.training_error);
  wire->compute_time_us(report.compute_time_us);
  wire->samples(report.counters.samples);
  wire->rejected(report.counters.rejected);
  wire->late(report.counters.late);
  wire->held(report.counters.held);
  wire->overridden(report.counters.overridden);
  wire->readback(report.readback);
  wire->learning_paused(report.learning_paused);
  wire->rollbacks(report.counters.rollbacks);
  wire->constrained(report.counters.constrained);
  wire->qp_failures(report.counters.qp_failures);
  wire->guarded(report.counters.guarded);
  wire->learning_warnings(report.learning_warnings);
  wire->network_output_at_bound(report.network_output_at_bound);
  wire->network_output_scale(report.network_output_scale);
  wire->network_input_scale(report.network_input_scale);
  wire->cv_state(report.cv_state);
  wire->bad_reads(report.bad_reads);
  wire->drive_term(report.drive_term);
  wire->took_over_at(report.took_over_at);
}

std::optional<LoopCommand> ToLoopCommand(const neurodmc::OperatorCommand& wire) {
  LoopCommand command;
  command.id = wire.id();
  switch (wire.command()) {
    case neurodmc::LEARNING_ON:
      command.kind = LoopCommand::Kind::kLearningOn;
      break;
    case neurodmc::LEARNING_OFF:
      command.kind = LoopCommand::Kind::kLearningOff;
      break;
    case neurodmc::RESET_WEIGHTS:
      command.kind = LoopCommand::Kind::kResetWeights;
      break;
    case neurodmc::SAVE_WEIGHTS:
      command.kind = LoopCommand::Kind::kSaveWeights;
      break;
    case neurodmc::AUTO:
      command.kind = LoopCommand::Kind::kAuto;
      break;
    case neurodmc::MANUAL:
      command.kind = LoopCommand::Kind::kManual;
      break;
    default:
      return std::nullopt;
  }
  command.argument = wire.argument().to_string();
  return command;
}

void Deliver(const neurodmc::Measurement& wire, ControllerPort::Receiver* receiver) {
  receiver->OnMeasurement(dds::LoopIdView(wire.loop_id()), wire.sequence_number(),
                          wire.sample_time(), dds::FromWire(wire.values()),
                          dds::FromWire(wire.applied_u()));
}

void Deliver(const neurodmc::Disturbance& wire, ControllerPort::Receiver* receiver) {
  receiver->OnDisturbance(dds::LoopIdView(wire.loop_id()), wire.sequence_number(),
                          dds::FromWire(wire.values()));
}

void Deliver(const neurodmc::SetPoint& wire, ControllerPort::Receiver* receiver) {
  receiver->OnSetPoint(dds::LoopIdView(wire.loop_id()), dds::FromWire(wire.values()));
}

void Deliver(const neurodmc::OperatorCommand& wire, ControllerPort::Receiver* receiver) {
  if (const std::optional<LoopCommand> command = ToLoopCommand(wire)) {
    receiver->OnCommand(dds::LoopIdView(wire.loop_id()), *command);
  }
}

}  // namespace neurodmc::controller
