#pragma once

#include <Eigen/Core>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/types.h"
#include "plant/app/fast_dds_plant_ports.h"

namespace neurodmc::bench {

/// This process's end of one peer of the loop benchmark (the controller, or the echo): a
/// participant of its own on the peer's domain, the plant's Fast DDS ports (their writers
/// and the control mailbox time each round trip), and, as a monitor would, optionally a
/// reader of the peer's ControllerStatus.
class BenchPeerEnd {
 public:
  /// @p qos: the QoS file (empty: the shipped one). @p initial_u: the held control before
  /// the first answer, as long as the peer's answers are. @p status_reader: also subscribe
  /// to the peer's statuses.
  /// @throws std::runtime_error when Fast DDS refuses an entity.
  /// @p security: this end's DDS Security identity (empty: unsecured).
  BenchPeerEnd(int domain, const std::string& qos, const std::string& loop_id,
               Eigen::VectorXd initial_u, bool status_reader,
               const dds::SecurityFiles& security = {});

  plant::FastDdsPlantPorts& ports() { return ports_; }

  /// Whether this side has matched the peer's endpoints: the set point reader too when
  /// @p setpoint, the status writer when there is a status reader.
  bool Matched(bool setpoint) const;

  /// The last sample's round trip, in µs: from just before its measurement was first
  /// written to the arrival of the control that answered it (at the start of the listener).
  double LastRoundTripUs() const;

  /// With a status reader: waits (at most @p timeout) until statuses of @p expected
  /// samples have come; returns how many did, and the compute times they reported. A
  /// sample's status counts once (a rejected re-offer of it gets a status too).
  std::uint64_t WaitForStatuses(std::uint64_t expected, std::chrono::nanoseconds timeout,
                                std::vector<double>* compute_us);
  bool has_status_reader() const { return status_reader_.has_value(); }

 private:
  void OnStatus(const neurodmc::ControllerStatus& status);

  const std::string loop_id_;
  dds::Participant participant_;
  plant::FastDdsPlantPorts ports_;
  std::mutex status_mutex_;
  std::condition_variable status_arrived_;
  std::optional<std::uint64_t> newest_status_;  // guarded by status_mutex_
  std::uint64_t statuses_ = 0;                  // guarded by status_mutex_
  std::vector<double> compute_us_;              // guarded by status_mutex_
  std::optional<dds::TypedReader<neurodmc::ControllerStatus>> status_reader_;
};

}  // namespace neurodmc::bench
