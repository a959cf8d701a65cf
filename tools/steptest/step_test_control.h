#pragma once

#include <Eigen/Core>
#include <string>

#include "idl/types.h"

namespace neurodmc::steptest {

/// The control that answers measurement @p m of the loop: the absolute MVs @p u, as a
/// controller would send them (u_dmc = u − the operating point, no network part), under the
/// measurement's sequence number and sample time. Reuses @p control's vectors.
void FillControlAction(const std::string& loop_id, const neurodmc::Measurement& m,
                       const Eigen::Ref<const Eigen::VectorXd>& u,
                       const Eigen::Ref<const Eigen::VectorXd>& operating_inputs,
                       neurodmc::ControlAction* control);

}  // namespace neurodmc::steptest
