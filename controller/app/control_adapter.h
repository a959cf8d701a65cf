#pragma once

#include <optional>

#include "control_action.h"
#include "controller/app/controller_port.h"
#include "controller/app/loop_command.h"
#include "controller/app/loop_report.h"
#include "controller_status.h"
#include "disturbance.h"
#include "measurement.h"
#include "operator_command.h"
#include "set_point.h"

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

/// Hands a wire sample to @p receiver as the transport does: the loop id as a view, the
/// vectors mapped, not copied (valid during the call only); a command of a kind this build
/// does not know is dropped. The DDS port and the fuzzers (tests/fuzz) both go through here.
void Deliver(const neurodmc::Measurement& wire, ControllerPort::Receiver* receiver);
void Deliver(const neurodmc::Disturbance& wire, ControllerPort::Receiver* receiver);
void Deliver(const neurodmc::SetPoint& wire, ControllerPort::Receiver* receiver);
void Deliver(const neurodmc::OperatorCommand& wire, ControllerPort::Receiver* receiver);

}  // namespace neurodmc::controller
