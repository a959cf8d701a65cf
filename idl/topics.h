#pragma once

// The DDS topic names of the neurodmc wire contract, one per IDL type.
//
// Form: "neurodmc/<type in snake_case>". The '/' separator is valid in the DDS topic-name
// grammar and is what ROS 2 uses on Fast DDS and Cyclone DDS alike ("rt/..."), so a peer
// of another vendor joins by using the same string and the same type name (the type names
// are the plain IDL names, e.g. "neurodmc::Measurement"; see idl/types.h). Loops are not
// separate topics: every topic is keyed by loop_id, so many loops share one domain.

namespace neurodmc::dds {

inline constexpr char kMeasurementTopic[] = "neurodmc/measurement";
inline constexpr char kDisturbanceTopic[] = "neurodmc/disturbance";
inline constexpr char kControlActionTopic[] = "neurodmc/control_action";
inline constexpr char kControllerStatusTopic[] = "neurodmc/controller_status";
inline constexpr char kSetPointTopic[] = "neurodmc/set_point";
inline constexpr char kOperatorCommandTopic[] = "neurodmc/operator_command";

}  // namespace neurodmc::dds
