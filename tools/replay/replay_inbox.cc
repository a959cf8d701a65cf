#include "tools/replay/replay_inbox.h"

namespace neurodmc::replay {

void ReplayInbox::PutControl(std::uint64_t sequence_number, const std::vector<double>& u) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!controls_.emplace(sequence_number, u).second) ++repeats_;
    if (!newest_control_ || sequence_number > *newest_control_) newest_control_ = sequence_number;
  }
  arrived_.notify_all();
}

void ReplayInbox::PutStatus(std::uint64_t sequence_number) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!newest_status_ || sequence_number > *newest_status_) newest_status_ = sequence_number;
  }
  arrived_.notify_all();
}

bool ReplayInbox::AnsweredLocked(std::uint64_t sequence_number, bool status_answers) const {
  return (newest_control_ && *newest_control_ >= sequence_number) ||
         (status_answers && newest_status_ && *newest_status_ >= sequence_number);
}

bool ReplayInbox::Answered(std::uint64_t sequence_number, bool status_answers) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return AnsweredLocked(sequence_number, status_answers);
}

bool ReplayInbox::WaitForAnswer(std::uint64_t sequence_number, bool status_answers,
                                TimePoint deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  return arrived_.wait_until(lock, deadline,
                             [&] { return AnsweredLocked(sequence_number, status_answers); });
}

std::optional<std::vector<double>> ReplayInbox::Control(std::uint64_t sequence_number) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = controls_.find(sequence_number);
  if (it == controls_.end()) return std::nullopt;
  return it->second;
}

std::size_t ReplayInbox::repeats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return repeats_;
}

}  // namespace neurodmc::replay
