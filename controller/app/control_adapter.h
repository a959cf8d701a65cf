#pragma once

#include <string>

#include "control_action.h"
#include "controller/app/controller_node.h"
#include "controller_status.h"

namespace neurodmc::controller {

/// Pure conversions from the node's decision to the wire types (no DDS entity needed).

/// The control action answering a measurement: U, U_c and U_n.
void FillControlAction(const NodeOutput& out, const std::string& loop_id,
                       neurodmc::ControlAction* wire);

/// The status of the same sample: the split, d̂, learning state, counters, compute time.
void FillControllerStatus(const NodeOutput& out, const ControllerNode& node,
                          const std::string& loop_id, double compute_time_us,
                          neurodmc::ControllerStatus* wire);

}  // namespace neurodmc::controller
