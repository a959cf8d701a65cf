#include "controller/app/control_adapter.h"

#include "idl/wire_vector.h"

namespace neurodmc::controller {

void FillControlAction(const NodeOutput& out, const std::string& loop_id,
                       neurodmc::ControlAction* wire) {
  wire->loop_id(loop_id);
  wire->sequence_number(out.sequence_number);
  wire->sample_time(out.sample_time);
  dds::ToWire(*out.u, &wire->u());  // absolute: operating point + U_c + U_n
  dds::ToWire(out.action->dmc.u_dmc, &wire->u_dmc());
  dds::ToWire(out.action->u_network, &wire->u_network());
}

void FillControllerStatus(const NodeOutput& out, const ControllerNode& node,
                          const std::string& loop_id, double compute_time_us,
                          neurodmc::ControllerStatus* wire) {
  wire->loop_id(loop_id);
  wire->sequence_number(out.sequence_number);
  wire->sample_time(out.sample_time);
  const ControlAction& action = *out.action;
  dds::ToWire(action.dmc.delta_u_model, &wire->delta_u_model());
  dds::ToWire(action.dmc.delta_u_disturbance, &wire->delta_u_disturbance());
  dds::ToWire(action.dmc.disturbance_estimate, &wire->disturbance_estimate());
  dds::ToWire(*out.setpoint, &wire->setpoint());
  wire->learning(node.learning());
  wire->auto_mode(node.automatic());
  wire->accepted(out.rejection == Rejection::kNone);
  wire->training_error(out.stepped ? action.training_error : 0.0);
  wire->compute_time_us(compute_time_us);
  wire->samples(node.counters().samples);
  wire->rejected(node.counters().rejected);
  wire->late(node.counters().late);
}

}  // namespace neurodmc::controller
