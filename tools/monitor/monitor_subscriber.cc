#include "tools/monitor/monitor_subscriber.h"

#include <string>

#include "idl/writer_id.h"

namespace neurodmc::monitor {

template <class T>
dds::ReaderOptions<T> MonitorSubscriber::OptionsFor(Monitor& monitor) {
  dds::ReaderOptions<T> options;
  options.on_sample = [&monitor](const T& sample, const eprosima::fastdds::dds::SampleInfo&) {
    monitor.Receive(sample);
  };
  return options;
}

MonitorSubscriber::MonitorSubscriber(const dds::Participant& participant, Monitor& monitor) {
  // The set point first: a late joiner gets the current one (TRANSIENT_LOCAL) before the
  // samples it applies to.
  set_point_.emplace(participant, OptionsFor<neurodmc::SetPoint>(monitor));
  // Their writers tell the controllers of a loop apart: one per loop is right.
  dds::ReaderOptions<neurodmc::ControllerStatus> statuses;
  statuses.on_sample = [&monitor](const neurodmc::ControllerStatus& s,
                                  const eprosima::fastdds::dds::SampleInfo& info) {
    monitor.Receive(s);
    // One per thread, reused: formatting a writer's id into a new string allocated per status.
    thread_local std::string writer;
    dds::FormatWriterId(info.publication_handle, &writer);
    monitor.NoteController(s.loop_id().to_string(), writer, s.drive_term(), s.took_over_at());
  };
  status_.emplace(participant, std::move(statuses));
  control_action_.emplace(participant, OptionsFor<neurodmc::ControlAction>(monitor));
  disturbance_.emplace(participant, OptionsFor<neurodmc::Disturbance>(monitor));
  // The plant disposes its measurement instance at the end of its run (idl/README.md).
  dds::ReaderOptions<neurodmc::Measurement> measurements =
      OptionsFor<neurodmc::Measurement>(monitor);
  measurements.on_disposed = [&monitor](const std::string& loop_id) { monitor.RunEnded(loop_id); };
  measurement_.emplace(participant, std::move(measurements));
}

bool MonitorSubscriber::WaitForWriters(std::chrono::nanoseconds timeout, bool measurement,
                                       bool disturbance, bool set_point, bool control_action,
                                       bool status) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::max(std::chrono::nanoseconds(0), deadline - std::chrono::steady_clock::now());
  };
  return (!measurement || measurement_->WaitForMatch(left())) &&
         (!disturbance || disturbance_->WaitForMatch(left())) &&
         (!set_point || set_point_->WaitForMatch(left())) &&
         (!control_action || control_action_->WaitForMatch(left())) &&
         (!status || status_->WaitForMatch(left()));
}

}  // namespace neurodmc::monitor
