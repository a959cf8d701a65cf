#include "tools/steptest/step_test_endpoints.h"

#include <fastdds/rtps/common/Time_t.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <utility>

#include "idl/wire_vector.h"
#include "tools/steptest/step_test_control.h"

namespace neurodmc::steptest {

StepTestEndpoints::StepTestEndpoints(const dds::Participant& participant, StepTestSession& session,
                                     std::string loop_id, Eigen::VectorXd operating_inputs)
    : session_(session),
      loop_id_(std::move(loop_id)),
      operating_inputs_(std::move(operating_inputs)),
      control_writer_(participant) {
  dds::ReaderOptions<neurodmc::Measurement> on_measurement;
  on_measurement.on_sample = [this](const neurodmc::Measurement& m, const auto& info) {
    if (m.loop_id() != loop_id_) return;
    Answer(m, 1e-9 * static_cast<double>(info.source_timestamp.to_ns()));
  };
  on_measurement.on_disposed = [this](const std::string& ended) {
    if (ended == loop_id_) session_.OnRunEnded();
  };
  dds::ReaderOptions<neurodmc::Disturbance> on_disturbance;
  on_disturbance.on_sample = [this](const neurodmc::Disturbance& d, const auto&) {
    if (d.loop_id() != loop_id_) return;
    session_.OnDisturbance(d.sequence_number(), dds::FromWire(d.values()));
  };
  measurement_reader_.emplace(participant, std::move(on_measurement));
  disturbance_reader_.emplace(participant, std::move(on_disturbance));
}

void StepTestEndpoints::Answer(const neurodmc::Measurement& m, double source_time) {
  thread_local neurodmc::ControlAction control;  // reused: no allocation after the first
  const auto answer = session_.OnMeasurement(m.sequence_number(), dds::FromWire(m.values()),
                                             source_time, dds::FromWire(m.applied_u()));
  if (!answer) return;
  FillControlAction(loop_id_, m, answer->u, operating_inputs_, &control);
  // Discovery is not symmetric: the plant may see our reader before we see its, and then
  // this control is lost. Never wait for the match here: this is a Fast DDS receive thread,
  // and blocking it stalled discovery itself (the writer then never matched, about 1 run in
  // 25). The plant re-offers sample 0 every second until its control comes (idl/README.md),
  // and the recorder answers a re-offer again.
  if (control_writer_.matched_readers() == 0) {
    spdlog::debug("no reader yet for the control of sample {}", m.sequence_number());
  }
  // On the clock of the source timestamps, to tell a control that came late (Record).
  // Taken before the write: a lockstep plant may advance and publish y(k+1) before
  // Write returns, and causality must never look like lateness.
  eprosima::fastrtps::rtps::Time_t written;
  eprosima::fastrtps::rtps::Time_t::now(written);
  if (!control_writer_.Write(control)) spdlog::error("control write failed");
  session_.OnControlWritten(answer->index, 1e-9 * static_cast<double>(written.to_ns()));
}

void StepTestEndpoints::Close() {
  measurement_reader_.reset();
  disturbance_reader_.reset();
  if (!control_writer_.WaitForAcknowledgments(std::chrono::seconds(2))) {
    spdlog::warn("not every control was acknowledged before exit");
  }
}

}  // namespace neurodmc::steptest
