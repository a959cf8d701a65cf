#include "tools/bench/echo_peer.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <utility>

#include "tools/process/process_support.h"

namespace neurodmc::bench {

EchoPeer::EchoPeer(int domain, std::string loop_id, const std::string& qos, bool status)
    : loop_id_(std::move(loop_id)),
      status_(status),
      participant_(domain, {qos, dds::kParticipantProfile, "neurodmc-bench-echo", ""}),
      control_writer_(participant_),
      status_writer_(participant_) {
  dds::ReaderOptions<neurodmc::Measurement> on_measurement;
  on_measurement.on_sample = [this](const neurodmc::Measurement& m, const auto&) {
    if (m.loop_id() == loop_id_) OnMeasurement(m);
  };
  dds::ReaderOptions<neurodmc::Disturbance> on_disturbance;
  on_disturbance.on_sample = [this](const neurodmc::Disturbance& d, const auto&) {
    if (d.loop_id() == loop_id_) OnDisturbance(d);
  };
  measurement_reader_.emplace(participant_, std::move(on_measurement));
  disturbance_reader_.emplace(participant_, std::move(on_disturbance));
}

EchoPeer::~EchoPeer() {
  measurement_reader_.reset();  // no listener runs while the members go
  disturbance_reader_.reset();
}

void EchoPeer::Run() {
  spdlog::info("echo for loop '{}' on domain {}{}", loop_id_, participant_.domain_id(),
               status_ ? " (with status)" : "");
  while (!process::ShutdownSignal::WaitFor(std::chrono::milliseconds(200))) {
  }
  measurement_reader_.reset();
  disturbance_reader_.reset();
  spdlog::info("stopped after {} replies", handled_.load());
}

namespace {

// One message of each kind per listener thread, reused, so nothing allocates after the
// first sample.
struct Reply {
  neurodmc::ControlAction control;
  neurodmc::ControllerStatus status;
};
Reply& ThreadReply() {
  thread_local Reply reply;
  return reply;
}

}  // namespace

// The controller's pairing rule: a measurement waits for the disturbance of its number.
// As the controller does, decide and fill under the mutex, write without it (an
// in-process reader would run inside Write()).
void EchoPeer::OnMeasurement(const neurodmc::Measurement& m) {
  Reply& reply = ThreadReply();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    num_outputs_ = m.values().size();
    if (!disturbance_sequence_ || *disturbance_sequence_ != m.sequence_number()) {
      pending_ = m.sequence_number();
      pending_sample_time_ = m.sample_time();
      return;
    }
    pending_.reset();
    Fill(m.sequence_number(), m.sample_time(), &reply.control, &reply.status);
  }
  Write(reply.control, reply.status);
}

void EchoPeer::OnDisturbance(const neurodmc::Disturbance& d) {
  Reply& reply = ThreadReply();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    disturbance_sequence_ = d.sequence_number();
    if (!pending_ || *pending_ != d.sequence_number()) return;
    pending_.reset();
    Fill(d.sequence_number(), pending_sample_time_, &reply.control, &reply.status);
  }
  Write(reply.control, reply.status);
}

void EchoPeer::Fill(std::uint64_t sequence_number, double sample_time,
                    neurodmc::ControlAction* control, neurodmc::ControllerStatus* status) {
  const std::size_t n = num_outputs_;
  const double echo = static_cast<double>(sequence_number);
  control->loop_id(loop_id_);
  control->sequence_number(sequence_number);
  control->sample_time(sample_time);
  control->u().assign(n, 0.0);
  control->u_dmc().assign(n, echo);
  control->u_network().assign(n, -echo);
  if (!status_) return;
  status->loop_id(loop_id_);
  status->sequence_number(sequence_number);
  status->sample_time(sample_time);
  status->delta_u_model().assign(n, 0.0);
  status->delta_u_disturbance().assign(n, 0.0);
  status->disturbance_estimate().assign(n, 0.0);
  status->setpoint().assign(n, 0.0);
  status->accepted(true);
  // The network's fields, of the controller's sizes (one disturbance), so that the status
  // costs what the controller's does.
  status->network_output_at_bound().assign(n, false);
  status->network_output_scale().assign(n, 1.0);
  status->network_input_scale().assign(1, 1.0);
  status->samples(++replies_);
}

void EchoPeer::Write(const neurodmc::ControlAction& control,
                     const neurodmc::ControllerStatus& status) {
  if (!control_writer_.Write(control)) spdlog::error("control write failed");
  if (status_ && !status_writer_.Write(status)) spdlog::error("status write failed");
  handled_.fetch_add(1);
}

}  // namespace neurodmc::bench
