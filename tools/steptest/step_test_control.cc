#include "tools/steptest/step_test_control.h"

#include "idl/wire_vector.h"

namespace neurodmc::steptest {

void FillControlAction(const std::string& loop_id, const neurodmc::Measurement& m,
                       const Eigen::Ref<const Eigen::VectorXd>& u,
                       const Eigen::Ref<const Eigen::VectorXd>& operating_inputs,
                       neurodmc::ControlAction* control) {
  control->loop_id(loop_id);
  control->sequence_number(m.sequence_number());
  control->sample_time(m.sample_time());
  dds::ToWire(u, &control->u());
  dds::ToWire(u - operating_inputs, &control->u_dmc());
  dds::ToWire(Eigen::VectorXd::Zero(u.size()), &control->u_network());
}

}  // namespace neurodmc::steptest
