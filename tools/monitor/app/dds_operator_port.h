#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>

#include "idl/participant.h"
#include "idl/typed_writer.h"
#include "idl/types.h"
#include "tools/monitor/hmi/operator_action.h"

namespace neurodmc::monitor {

/// The web page's actions on the wire: a SetPoint and an OperatorCommand writer (the shipped
/// profiles: reliable, with a 50 ms heartbeat, so a write is confirmed within a heartbeat
/// once every matched reader acknowledged it; the monitor's own set point reader is one).
/// Made before the participant is enabled. Under DDS Security the monitor's identity must be
/// an operator's (keystore role `operator`), or the start fails naming the topic.
class DdsOperatorPort final : public hmi::OperatorPort {
 public:
  explicit DdsOperatorPort(const dds::Participant& participant);

  hmi::Delivery SendSetPoint(const std::string& loop_id, double sample_time,
                             const Eigen::VectorXd& values) override;
  hmi::Delivery SendCommand(const std::string& loop_id, neurodmc::CommandKind kind) override;

 private:
  std::mutex mutex_;  // the page's requests come from several server threads
  dds::TypedWriter<neurodmc::SetPoint> set_points_;
  dds::TypedWriter<neurodmc::OperatorCommand> commands_;
  // Unique per command across restarts of the monitor: the controller drops a repeated id.
  std::uint64_t next_id_;
};

}  // namespace neurodmc::monitor
