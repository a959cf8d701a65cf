#pragma once

#include <optional>

#include "control_action.h"
#include "controller/app/loop_command.h"
#include "controller/app/loop_report.h"
#include "controller_status.h"
#include "operator_command.h"

namespace neurodmc::controller {

/// Pure conversions between the controller application's types and the wire types (no DDS
/// entity needed). The Fill* functions reuse the message's sequences: into a message reused
/// for the next sample they allocate nothing.

/// The control answering a measurement: U, U_c and U_n.
void FillControlAction(const LoopReport& report, neurodmc::ControlAction* wire);

/// The status of the same sample: the split, d̂, the set point, learning state, counters,
/// compute time.
void FillControllerStatus(const LoopReport& report, neurodmc::ControllerStatus* wire);

/// An operator's command as the loop takes it; none for a command kind this build does not
/// know (a newer sender).
std::optional<LoopCommand> ToLoopCommand(const neurodmc::OperatorCommand& wire);

}  // namespace neurodmc::controller
