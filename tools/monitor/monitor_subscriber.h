#pragma once

#include <chrono>
#include <optional>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/types.h"
#include "tools/monitor/monitor.h"

namespace neurodmc::monitor {

/// The DDS side of the monitor: a reader per topic of a loop (Measurement, Disturbance,
/// SetPoint, ControlAction, ControllerStatus), each handing its samples to the Monitor from
/// its listener.
///
/// The readers take the profiles' QoS as they are: they request no deadline and no
/// liveliness lease, so they match every writer however slow it is configured to be, and
/// Fast DDS reschedules no timer per sample received (idl/README.md, "Why readers request
/// no deadline").
class MonitorSubscriber {
 public:
  /// @p monitor must outlive this object. Destroying it stops every callback.
  /// @throws std::runtime_error when Fast DDS refuses a reader.
  MonitorSubscriber(const dds::Participant& participant, Monitor& monitor);

  /// Waits until each of the given readers has a writer, at most @p timeout (for tests).
  [[nodiscard]] bool WaitForWriters(std::chrono::nanoseconds timeout, bool measurement,
                                    bool disturbance, bool set_point, bool control_action,
                                    bool status) const;

 private:
  template <class T>
  static dds::ReaderOptions<T> OptionsFor(Monitor& monitor);

  std::optional<dds::TypedReader<neurodmc::Measurement>> measurement_;
  std::optional<dds::TypedReader<neurodmc::Disturbance>> disturbance_;
  std::optional<dds::TypedReader<neurodmc::SetPoint>> set_point_;
  std::optional<dds::TypedReader<neurodmc::ControlAction>> control_action_;
  std::optional<dds::TypedReader<neurodmc::ControllerStatus>> status_;
};

}  // namespace neurodmc::monitor
