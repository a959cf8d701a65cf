#include "tools/bench/echo_peer.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

#include "idl/wire_loop_id.h"
#include "tools/process/process_support.h"

namespace neurodmc::bench {

EchoPeer::EchoPeer(int domain, std::vector<std::string> loop_ids, const std::string& qos,
                   bool status)
    : status_(status),
      participant_(domain, {qos, dds::kParticipantProfile, "neurodmc-bench-echo", ""}),
      control_writer_(participant_),
      status_writer_(participant_) {
  std::sort(loop_ids.begin(), loop_ids.end());
  if (loop_ids.empty()) throw std::invalid_argument("bench-echo: no loop to answer");
  if (std::adjacent_find(loop_ids.begin(), loop_ids.end()) != loop_ids.end()) {
    throw std::invalid_argument("bench-echo: a loop is given twice");
  }
  loops_.resize(loop_ids.size());
  for (std::size_t i = 0; i < loop_ids.size(); ++i) loops_[i].id = std::move(loop_ids[i]);
  dds::ReaderOptions<neurodmc::Measurement> on_measurement;
  on_measurement.on_sample = [this](const neurodmc::Measurement& m, const auto&) {
    if (Loop* loop = Find(dds::LoopIdView(m.loop_id()))) OnMeasurement(*loop, m);
  };
  dds::ReaderOptions<neurodmc::Disturbance> on_disturbance;
  on_disturbance.on_sample = [this](const neurodmc::Disturbance& d, const auto&) {
    if (Loop* loop = Find(dds::LoopIdView(d.loop_id()))) OnDisturbance(*loop, d);
  };
  measurement_reader_.emplace(participant_, std::move(on_measurement));
  disturbance_reader_.emplace(participant_, std::move(on_disturbance));
}

EchoPeer::~EchoPeer() {
  measurement_reader_.reset();  // no listener runs while the members go
  disturbance_reader_.reset();
}

void EchoPeer::Run() {
  spdlog::info("echo for {} loop(s), the first '{}', on domain {}{}", loops_.size(),
               loops_.front().id, participant_.domain_id(), status_ ? " (with status)" : "");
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

EchoPeer::Loop* EchoPeer::Find(std::string_view loop_id) {
  const auto at = std::lower_bound(
      loops_.begin(), loops_.end(), loop_id,
      [](const Loop& loop, std::string_view key) { return std::string_view(loop.id) < key; });
  return at != loops_.end() && at->id == loop_id ? &*at : nullptr;
}

// The controller's pairing rule: a measurement waits for the disturbance of its number.
// As the controller does, decide and fill under the mutex, write without it (an
// in-process reader would run inside Write()).
void EchoPeer::OnMeasurement(Loop& loop, const neurodmc::Measurement& m) {
  Reply& reply = ThreadReply();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    loop.num_outputs = m.values().size();
    if (!loop.disturbance_sequence || *loop.disturbance_sequence != m.sequence_number()) {
      loop.pending = m.sequence_number();
      loop.pending_sample_time = m.sample_time();
      return;
    }
    loop.pending.reset();
    Fill(loop, m.sequence_number(), m.sample_time(), &reply.control, &reply.status);
  }
  Write(reply.control, reply.status);
}

void EchoPeer::OnDisturbance(Loop& loop, const neurodmc::Disturbance& d) {
  Reply& reply = ThreadReply();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    loop.disturbance_sequence = d.sequence_number();
    if (!loop.pending || *loop.pending != d.sequence_number()) return;
    loop.pending.reset();
    Fill(loop, d.sequence_number(), loop.pending_sample_time, &reply.control, &reply.status);
  }
  Write(reply.control, reply.status);
}

void EchoPeer::Fill(Loop& loop, std::uint64_t sequence_number, double sample_time,
                    neurodmc::ControlAction* control, neurodmc::ControllerStatus* status) {
  const std::size_t n = loop.num_outputs;
  const double echo = static_cast<double>(sequence_number);
  control->loop_id(loop.id);
  control->sequence_number(sequence_number);
  control->sample_time(sample_time);
  control->u().assign(n, 0.0);
  control->u_dmc().assign(n, echo);
  control->u_network().assign(n, -echo);
  if (!status_) return;
  status->loop_id(loop.id);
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
  status->samples(++loop.replies);
}

void EchoPeer::Write(const neurodmc::ControlAction& control,
                     const neurodmc::ControllerStatus& status) {
  if (!control_writer_.Write(control)) spdlog::error("control write failed");
  if (status_ && !status_writer_.Write(status)) spdlog::error("status write failed");
  handled_.fetch_add(1);
}

}  // namespace neurodmc::bench
