#include "controller/app/dds_controller_port.h"

#include <spdlog/spdlog.h>

#include <string_view>
#include <utility>

#include "controller/app/control_adapter.h"
#include "idl/wire_loop_id.h"
#include "idl/writer_id.h"

namespace neurodmc::controller {
DdsControllerPort::DdsControllerPort(dds::Participant& participant)
    : participant_(participant), control_writer_(participant), status_writer_(participant) {}

void DdsControllerPort::Open(Receiver* receiver) {
  using dds::ReaderOptions;
  ReaderOptions<neurodmc::Measurement> on_measurement;
  on_measurement.on_sample = [receiver](const neurodmc::Measurement& m, const auto&) {
    Deliver(m, receiver);
  };
  on_measurement.on_disposed = [receiver](const std::string& loop_id) {
    receiver->OnRunEnded(loop_id);
  };
  ReaderOptions<neurodmc::Disturbance> on_disturbance;
  on_disturbance.on_sample = [receiver](const neurodmc::Disturbance& d, const auto&) {
    Deliver(d, receiver);
  };
  ReaderOptions<neurodmc::SetPoint> on_setpoint;
  on_setpoint.on_sample = [receiver](const neurodmc::SetPoint& s, const auto&) {
    Deliver(s, receiver);
  };
  ReaderOptions<neurodmc::OperatorCommand> on_command;
  on_command.on_sample = [receiver](const neurodmc::OperatorCommand& c, const auto&) {
    Deliver(c, receiver);
  };
  // The statuses of every controller of the domain: one of another writer on a loop we
  // serve is a second controller on it.
  ReaderOptions<neurodmc::ControllerStatus> on_status;
  on_status.on_sample = [this, receiver](const neurodmc::ControllerStatus& s,
                                         const eprosima::fastdds::dds::SampleInfo& info) {
    // Before that, no status of ours exists, and another's is heard again next sample.
    if (!own_known_.load(std::memory_order_acquire)) return;
    if (info.publication_handle == own_status_writer_) return;
    // One per thread, reused: a hot standby hears the primary's status every sample.
    thread_local OtherControllerStatus other;
    dds::FormatWriterId(info.publication_handle, &other.writer);
    other.sequence_number = s.sequence_number();
    other.samples = s.samples();
    other.drive_term = s.drive_term();
    other.accepted = s.accepted();
    other.delta_u_model = s.delta_u_model();
    other.delta_u_disturbance = s.delta_u_disturbance();
    other.disturbance_estimate = s.disturbance_estimate();
    receiver->OnOtherController(dds::LoopIdView(s.loop_id()), other, own_writer_id_);
  };
  try {
    status_reader_.emplace(participant_, std::move(on_status));
    measurement_reader_.emplace(participant_, std::move(on_measurement));
    disturbance_reader_.emplace(participant_, std::move(on_disturbance));
    setpoint_reader_.emplace(participant_, std::move(on_setpoint));
    command_reader_.emplace(participant_, std::move(on_command));
    participant_.Enable();
    // Its handle after Enable: DDS Security changes the participant's GUID prefix there.
    own_status_writer_ = status_writer_.publication_handle();
    own_writer_id_ = dds::WriterId(own_status_writer_);
    own_known_.store(true, std::memory_order_release);
  } catch (...) {
    Close();
    throw;
  }
}

void DdsControllerPort::Close() {
  status_reader_.reset();
  measurement_reader_.reset();
  disturbance_reader_.reset();
  setpoint_reader_.reset();
  command_reader_.reset();
}

void DdsControllerPort::Publish(const LoopReport& report) {
  // One message of each kind per thread, reused: after the first sample nothing allocates.
  thread_local neurodmc::ControlAction control;
  thread_local neurodmc::ControllerStatus status;
  // Both filled before either is written: with a reader in this process, its listener runs
  // inside Write().
  if (report.publish_control) FillControlAction(report, &control);
  FillControllerStatus(report, &status);
  if (report.publish_control) {
    // Never waits for the plant's reader: in triggered mode this is a Fast DDS receive
    // thread, and blocking it can stall discovery itself. A control written before our
    // writer sees the plant's reader is lost; the plant re-offers sample 0 until one comes
    // (idl/README.md), and a clocked plant holds its last control.
    if (control_writer_.matched_readers() == 0) {
      spdlog::debug("no reader yet for the control of sample {}", control.sequence_number());
    }
    if (!control_writer_.Write(control)) spdlog::error("control write failed");
  }
  if (!status_writer_.Write(status)) spdlog::error("status write failed");
}

bool DdsControllerPort::Flush(std::chrono::nanoseconds timeout) {
  return status_writer_.WaitForAcknowledgments(timeout) &&
         control_writer_.WaitForAcknowledgments(timeout);
}

}  // namespace neurodmc::controller
