#pragma once

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <string_view>

#include "controller/app/loop_command.h"
#include "controller/app/loop_report.h"
#include "controller/app/other_controller_status.h"

namespace neurodmc::controller {

/// The transport as a controller application sees it: samples in, answers out. The DDS
/// adapter implements it (DdsControllerPort); tests use a fake. No transport type crosses it.
class ControllerPort {
 public:
  /// What the transport hands the samples to. It calls from its own threads, possibly from
  /// several at once; the vectors are valid only during the call.
  class Receiver {
   public:
    virtual ~Receiver() = default;
    /// @p applied_u: the measurement's applied-MV readback; empty when it carries none.
    virtual void OnMeasurement(std::string_view loop_id, std::uint64_t sequence_number,
                               double sample_time, const Eigen::Ref<const Eigen::VectorXd>& values,
                               const Eigen::Ref<const Eigen::VectorXd>& applied_u) = 0;
    virtual void OnDisturbance(std::string_view loop_id, std::uint64_t sequence_number,
                               const Eigen::Ref<const Eigen::VectorXd>& values) = 0;
    virtual void OnSetPoint(std::string_view loop_id,
                            const Eigen::Ref<const Eigen::VectorXd>& values) = 0;
    virtual void OnCommand(std::string_view loop_id, const LoopCommand& command) = 0;
    /// The plant of @p loop_id announced the end of its run (idl/README.md).
    virtual void OnRunEnded(std::string_view loop_id) = 0;
    /// A status of @p loop_id from another controller (@p other); @p own is this one's
    /// status writer.
    virtual void OnOtherController(std::string_view loop_id, const OtherControllerStatus& other,
                                   const std::string& own) = 0;
  };

  virtual ~ControllerPort() = default;

  /// Starts handing every sample to @p receiver, until Close().
  /// @throws std::runtime_error when the transport refuses (nothing is left open).
  virtual void Open(Receiver* receiver) = 0;
  /// Stops: once it returns, no call to the receiver runs or will run.
  virtual void Close() = 0;
  /// Publishes one answer: the control when `report.publish_control`, and the status. Called
  /// from the thread that made the answer, with no lock of the application held. Must not
  /// throw; real-time path: allocates nothing once warmed up.
  virtual void Publish(const LoopReport& report) = 0;
  /// Waits up to @p timeout until every published answer is acknowledged; whether it was.
  [[nodiscard]] virtual bool Flush(std::chrono::nanoseconds timeout) = 0;
};

}  // namespace neurodmc::controller
