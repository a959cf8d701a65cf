#include "tools/monitor/app/dds_operator_port.h"

#include <chrono>

#include "idl/wire_vector.h"

namespace neurodmc::monitor {

namespace {

constexpr auto kAcknowledgeTimeout = std::chrono::seconds(2);

std::uint64_t FirstCommandId() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

}  // namespace

DdsOperatorPort::DdsOperatorPort(const dds::Participant& participant)
    : set_points_(participant), commands_(participant), next_id_(FirstCommandId()) {}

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
