#pragma once

// The wire types as Cyclone DDS's idlc compiles them from the same idl/*.idl (C structs
// neurodmc_Measurement, ...; generated into this folder's build tree, apart from fastddsgen's
// output, since both name their headers measurement.h), and for each its topic and QoS.
//
// Interoperability with the Fast DDS processes needs the same topic name (idl/topics.h) and
// the same registered type name: idlc gives "neurodmc::Measurement", as fastddsgen does.

#include "control_action.h"
#include "controller_status.h"
#include "disturbance.h"
#include "idl/topics.h"
#include "measurement.h"
#include "plant/cyclone/cyclone_qos.h"
#include "set_point.h"

namespace neurodmc::cyclone {

/// What the Cyclone layer needs to know about a wire type T.
template <class T>
struct CycloneTopic;  // Defined only for the wire types below.

template <>
struct CycloneTopic<neurodmc_Measurement> {
  static const dds_topic_descriptor_t* descriptor() { return &neurodmc_Measurement_desc; }
  static constexpr const char* kTopic = dds::kMeasurementTopic;
  static Qos MakeQos() { return ControlPathQos(); }
};

template <>
struct CycloneTopic<neurodmc_Disturbance> {
  static const dds_topic_descriptor_t* descriptor() { return &neurodmc_Disturbance_desc; }
  static constexpr const char* kTopic = dds::kDisturbanceTopic;
  static Qos MakeQos() { return ControlPathQos(); }
};

template <>
struct CycloneTopic<neurodmc_ControlAction> {
  static const dds_topic_descriptor_t* descriptor() { return &neurodmc_ControlAction_desc; }
  static constexpr const char* kTopic = dds::kControlActionTopic;
  static Qos MakeQos() { return ControlPathQos(); }
};

template <>
struct CycloneTopic<neurodmc_ControllerStatus> {
  static const dds_topic_descriptor_t* descriptor() { return &neurodmc_ControllerStatus_desc; }
  static constexpr const char* kTopic = dds::kControllerStatusTopic;
  static Qos MakeQos() { return StatusQos(); }
};

template <>
struct CycloneTopic<neurodmc_SetPoint> {
  static const dds_topic_descriptor_t* descriptor() { return &neurodmc_SetPoint_desc; }
  static constexpr const char* kTopic = dds::kSetPointTopic;
  static Qos MakeQos() { return SetPointQos(); }
};

}  // namespace neurodmc::cyclone
