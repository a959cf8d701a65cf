#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "idl/participant.h"
#include "idl/types.h"
#include "tools/process/transport_options.h"
#include "tools/relay/app/forwarder.h"
#include "tools/relay/fault_spec.h"

namespace neurodmc::relay {

/// What neurodmc-relay is asked to do (its command line).
struct RelayOptions {
  int plant_domain = 7;
  int controller_domain = 8;
  FaultSpec faults;
  /// Forward nothing once this many measurements have come from the plant (none: never).
  std::optional<std::uint64_t> blackout_after;
  /// How long a blackout lasts, in seconds (0: to the end).
  double blackout_seconds = 0.0;
  int wait_readers = 1;
  double discovery_timeout = 15.0;
  std::string summary;
  std::string log_level = "info";
  process::TransportOptions transport;
};

/// The newest status of a loop that the relay carried: what the controller said it did.
struct LastStatus {
  std::uint64_t sequence_number = 0;
  std::uint64_t samples = 0;
  std::uint64_t rejected = 0;
  std::uint64_t held = 0;
  std::uint64_t overridden = 0;
};

/// Two DDS domains joined: the plant's and the controller's. Measurement and Disturbance go
/// from the plant's to the controller's, ControlAction back, each through a FaultyPath with
/// the faults asked for (each its own stream of the seed). SetPoint and OperatorCommand go
/// to the controller's side and ControllerStatus to the plant's, untouched, so a monitor or
/// an operator tool works on either side. The plant's side is joined only once the
/// controller's has matched: a plant that finds the relay finds a controller behind it.
class Relay {
 public:
  /// @throws std::runtime_error when Fast DDS refuses an entity.
  explicit Relay(const RelayOptions& options);

  /// Waits for the controller, joins the plant's domain, and forwards until a stop request
  /// (starting and ending a blackout when asked). Returns the process exit code (3: no
  /// controller within the discovery timeout).
  int Run();

  /// The counters of every path, the blackout and the controller's last statuses.
  nlohmann::ordered_json Summary() const;
  /// The counters in a few lines, for the log at exit.
  std::string Report() const;

 private:
  void ObserveMeasurement();
  void SetBlackout(bool on);

  const RelayOptions options_;
  dds::Participant plant_side_;
  dds::Participant controller_side_;
  Forwarder<neurodmc::Measurement> measurements_;
  Forwarder<neurodmc::Disturbance> disturbances_;
  Forwarder<neurodmc::ControlAction> controls_;
  Forwarder<neurodmc::SetPoint> set_points_;
  Forwarder<neurodmc::OperatorCommand> commands_;
  Forwarder<neurodmc::ControllerStatus> statuses_;

  std::atomic<std::uint64_t> measurements_seen_{0};
  std::atomic<bool> blackout_asked_{false};
  bool blackout_ = false;
  std::optional<std::chrono::steady_clock::time_point> blackout_started_;
  std::optional<std::uint64_t> blackout_sequence_;  // the first measurement not forwarded
  std::uint64_t blackouts_ = 0;
  std::atomic<std::uint64_t> first_blacked_out_{0};  // the measurement that started it
  mutable std::mutex statuses_mutex_;
  std::map<std::string, LastStatus> last_status_;
};

}  // namespace neurodmc::relay
