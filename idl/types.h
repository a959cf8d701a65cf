#pragma once

// The generated wire types (fastddsgen output in build/idl/generated/, never committed)
// and, for each, its Fast DDS type support, topic and default QoS profiles.
//
// Registered type names are the plain IDL names ("neurodmc::Measurement", ...): fastddsgen
// runs without -typeros2, so peers of other vendors built from the same IDL match.

#include "control_action.h"
#include "control_actionPubSubTypes.h"
#include "controller_status.h"
#include "controller_statusPubSubTypes.h"
#include "disturbance.h"
#include "disturbancePubSubTypes.h"
#include "idl/qos.h"
#include "idl/topics.h"
#include "measurement.h"
#include "measurementPubSubTypes.h"
#include "operator_command.h"
#include "operator_commandPubSubTypes.h"
#include "set_point.h"
#include "set_pointPubSubTypes.h"

namespace neurodmc::dds {

/// What the typed layer needs to know about a wire type T: its PubSubType, its topic and
/// the QoS profiles its writers and readers use unless told otherwise.
template <class T>
struct TopicTraits;  // Defined only for the wire types below.

template <>
struct TopicTraits<neurodmc::Measurement> {
  using PubSubType = neurodmc::MeasurementPubSubType;
  static constexpr const char* kTypeName = "neurodmc::Measurement";
  static constexpr const char* kTopic = kMeasurementTopic;
  static constexpr const char* kWriterProfile = kControlPathWriterProfile;
  static constexpr const char* kReaderProfile = kControlPathReaderProfile;
};

template <>
struct TopicTraits<neurodmc::Disturbance> {
  using PubSubType = neurodmc::DisturbancePubSubType;
  static constexpr const char* kTypeName = "neurodmc::Disturbance";
  static constexpr const char* kTopic = kDisturbanceTopic;
  static constexpr const char* kWriterProfile = kControlPathWriterProfile;
  static constexpr const char* kReaderProfile = kControlPathReaderProfile;
};

template <>
struct TopicTraits<neurodmc::ControlAction> {
  using PubSubType = neurodmc::ControlActionPubSubType;
  static constexpr const char* kTypeName = "neurodmc::ControlAction";
  static constexpr const char* kTopic = kControlActionTopic;
  static constexpr const char* kWriterProfile = kControlPathWriterProfile;
  static constexpr const char* kReaderProfile = kControlPathReaderProfile;
};

template <>
struct TopicTraits<neurodmc::ControllerStatus> {
  using PubSubType = neurodmc::ControllerStatusPubSubType;
  static constexpr const char* kTypeName = "neurodmc::ControllerStatus";
  static constexpr const char* kTopic = kControllerStatusTopic;
  static constexpr const char* kWriterProfile = kStatusWriterProfile;
  static constexpr const char* kReaderProfile = kStatusReaderProfile;
};

template <>
struct TopicTraits<neurodmc::SetPoint> {
  using PubSubType = neurodmc::SetPointPubSubType;
  static constexpr const char* kTypeName = "neurodmc::SetPoint";
  static constexpr const char* kTopic = kSetPointTopic;
  static constexpr const char* kWriterProfile = kSetPointWriterProfile;
  static constexpr const char* kReaderProfile = kSetPointReaderProfile;
};

template <>
struct TopicTraits<neurodmc::OperatorCommand> {
  using PubSubType = neurodmc::OperatorCommandPubSubType;
  static constexpr const char* kTypeName = "neurodmc::OperatorCommand";
  static constexpr const char* kTopic = kOperatorCommandTopic;
  static constexpr const char* kWriterProfile = kCommandWriterProfile;
  static constexpr const char* kReaderProfile = kCommandReaderProfile;
};

}  // namespace neurodmc::dds
