#include "tools/bench/bench_peer_end.h"

#include <utility>

namespace neurodmc::bench {

namespace {

dds::ParticipantOptions EndOptions(const std::string& qos, const dds::SecurityFiles& security) {
  dds::ParticipantOptions options;
  options.qos_file = qos;
  options.name = "neurodmc-bench-loop";
  options.security = security;
  return options;
}

}  // namespace

BenchPeerEnd::BenchPeerEnd(int domain, const std::string& qos, const std::string& loop_id,
                           Eigen::VectorXd initial_u, bool status_reader,
                           const dds::SecurityFiles& security)
    : loop_id_(loop_id),
      participant_(domain, EndOptions(qos, security)),
      ports_(participant_, loop_id, std::move(initial_u)) {
  if (status_reader) {
    dds::ReaderOptions<neurodmc::ControllerStatus> on_status;
    on_status.on_sample = [this](const neurodmc::ControllerStatus& status, const auto&) {
      OnStatus(status);
    };
    status_reader_.emplace(participant_, std::move(on_status));
  }
}

bool BenchPeerEnd::Matched(bool setpoint) const {
  return ports_.Matched(1, setpoint ? 1 : 0) &&
         (!status_reader_ || status_reader_->matched_writers() > 0);
}

double BenchPeerEnd::LastRoundTripUs() const {
  return std::chrono::duration<double, std::micro>(ports_.mailbox().arrival() -
                                                   ports_.writers().first_offer_time())
      .count();
}

void BenchPeerEnd::OnStatus(const neurodmc::ControllerStatus& status) {
  if (status.loop_id() != loop_id_) return;
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    if (newest_status_ && status.sequence_number() <= *newest_status_) return;
    newest_status_ = status.sequence_number();
    ++statuses_;
    compute_us_.push_back(status.compute_time_us());
  }
  status_arrived_.notify_all();
}

std::uint64_t BenchPeerEnd::WaitForStatuses(std::uint64_t expected,
                                            std::chrono::nanoseconds timeout,
                                            std::vector<double>* compute_us) {
  std::unique_lock<std::mutex> lock(status_mutex_);
  status_arrived_.wait_for(lock, timeout, [&] { return statuses_ >= expected; });
  *compute_us = compute_us_;
  return statuses_;
}

}  // namespace neurodmc::bench
