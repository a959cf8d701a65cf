#include "tools/monitor/app/dds_operator_port.h"

#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <stdexcept>

#include "idl/wire_vector.h"

namespace neurodmc::monitor {

namespace {

constexpr auto kAcknowledgeTimeout = std::chrono::seconds(2);

// A reliable reader acknowledges on a heartbeat, and Fast DDS's default period is 3 s: a
// write then waited longer than the page's timeout. The operator's writers announce each
// sample at once (heartbeats are not part of the QoS a reader matches on).
void HeartbeatOften(eprosima::fastdds::dds::DataWriter* writer) {
  eprosima::fastdds::dds::DataWriterQos qos = writer->get_qos();
  qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
  if (writer->set_qos(qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("--http: Fast DDS refused the operator writers' heartbeat period");
  }
}

std::uint64_t FirstCommandId() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

}  // namespace

DdsOperatorPort::DdsOperatorPort(const dds::Participant& participant)
    : set_points_(participant), commands_(participant), next_id_(FirstCommandId()) {
  HeartbeatOften(set_points_.native());
  HeartbeatOften(commands_.native());
}

hmi::Delivery DdsOperatorPort::SendSetPoint(const std::string& loop_id, double sample_time,
                                            const Eigen::VectorXd& values) {
  std::lock_guard<std::mutex> lock(mutex_);
  neurodmc::SetPoint p;
  p.loop_id(loop_id);
  p.sample_time(sample_time);
  dds::ToWire(values, &p.values());
  hmi::Delivery d;
  d.readers = set_points_.matched_readers();
  d.written = set_points_.Write(p);
  d.acknowledged = d.written && set_points_.WaitForAcknowledgments(kAcknowledgeTimeout);
  return d;
}

hmi::Delivery DdsOperatorPort::SendCommand(const std::string& loop_id, neurodmc::CommandKind kind) {
  std::lock_guard<std::mutex> lock(mutex_);
  neurodmc::OperatorCommand c;
  c.loop_id(loop_id);
  c.id(next_id_++);
  c.command(kind);
  hmi::Delivery d;
  d.id = c.id();
  d.readers = commands_.matched_readers();
  d.written = commands_.Write(c);
  d.acknowledged = d.written && commands_.WaitForAcknowledgments(kAcknowledgeTimeout);
  return d;
}

}  // namespace neurodmc::monitor
