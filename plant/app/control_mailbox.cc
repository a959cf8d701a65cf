#include "plant/app/control_mailbox.h"

namespace neurodmc::plant {

ControlHold::Verdict ControlMailbox::Put(std::uint64_t sequence_number,
                                         const Eigen::Ref<const Eigen::VectorXd>& u,
                                         RunTime arrival) {
  ControlHold::Verdict verdict;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    verdict = hold_.Put(sequence_number, u);
    if (verdict == ControlHold::Verdict::kHeld) arrival_ = arrival;
  }
  if (verdict == ControlHold::Verdict::kHeld) held_.notify_all();
  return verdict;
}

bool ControlMailbox::WaitUntil(std::uint64_t sequence_number, RunTime deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  return held_.wait_until(lock, deadline, [&] { return hold_.Answers(sequence_number); });
}

bool ControlMailbox::Take(std::uint64_t sequence_number, Eigen::VectorXd* u, RunTime* arrival) {
  std::lock_guard<std::mutex> lock(mutex_);
  *u = hold_.u();
  if (arrival != nullptr) *arrival = arrival_;
  return hold_.Answers(sequence_number);
}

RunTime ControlMailbox::arrival() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return arrival_;
}

long ControlMailbox::malformed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return hold_.malformed();
}

long ControlMailbox::repeats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return hold_.repeats();
}

}  // namespace neurodmc::plant
