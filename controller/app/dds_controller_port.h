#pragma once

#include <atomic>
#include <chrono>
#include <optional>
#include <string>

#include "controller/app/controller_port.h"
#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"

namespace neurodmc::controller {

/// A controller application's transport over Fast DDS: readers of Measurement, Disturbance,
/// SetPoint and OperatorCommand whose listeners hand each sample to the receiver (so that a
/// triggered loop steps inside the listener, the fastest path on Fast DDS), and writers of
/// ControlAction and ControllerStatus. Samples of every loop come; the receiver routes.
class DdsControllerPort final : public ControllerPort {
 public:
  /// Creates the writers on @p participant, which must outlive the port. Make it with
  /// ParticipantOptions::enable_later: Open() enables it once every endpoint exists.
  /// @throws std::runtime_error when Fast DDS refuses a topic or a writer.
  explicit DdsControllerPort(dds::Participant& participant);

  /// Creates the readers, then enables the participant (discovery starts only now, so no
  /// endpoint is created while Fast DDS pairs the plant's).
  /// @throws std::runtime_error when Fast DDS refuses one.
  void Open(Receiver* receiver) override;
  /// Deletes the readers.
  void Close() override;
  /// Writes the control and the status; never waits for a reader (see the .cc).
  void Publish(const LoopReport& report) override;
  [[nodiscard]] bool Flush(std::chrono::nanoseconds timeout) override;

 private:
  dds::Participant& participant_;
  dds::TypedWriter<neurodmc::ControlAction> control_writer_;
  dds::TypedWriter<neurodmc::ControllerStatus> status_writer_;
  // Our status writer as readers see it, known once the participant is enabled (DDS
  // Security changes its GUID prefix there): written in Open, then own_known_ is set
  // (release); the status listener reads them only after it sees own_known_ (acquire).
  eprosima::fastrtps::rtps::InstanceHandle_t own_status_writer_;
  std::string own_writer_id_;
  std::atomic<bool> own_known_{false};
  std::optional<dds::TypedReader<neurodmc::ControllerStatus>> status_reader_;
  std::optional<dds::TypedReader<neurodmc::Measurement>> measurement_reader_;
  std::optional<dds::TypedReader<neurodmc::Disturbance>> disturbance_reader_;
  std::optional<dds::TypedReader<neurodmc::SetPoint>> setpoint_reader_;
  std::optional<dds::TypedReader<neurodmc::OperatorCommand>> command_reader_;
};

}  // namespace neurodmc::controller
