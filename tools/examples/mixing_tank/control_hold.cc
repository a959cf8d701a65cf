#include "control_hold.h"

#include <cmath>

namespace mixing_tank {

void ControlHold::Put(std::uint64_t sequence, const std::vector<double>& u) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (u.size() != u_.size() || !std::isfinite(u[0]) || !std::isfinite(u[1])) {
      ++counts_.malformed;
      return;
    }
    if (latest_ && sequence <= *latest_) {
      // A repeat (we re-offered sample 0) or one overtaken by a newer control.
      if (sequence < *latest_) ++counts_.stale;
      return;
    }
    u_ = {u[0], u[1]};
    latest_ = sequence;
    ++counts_.answered;
  }
  arrived_.notify_all();
}

bool ControlHold::WaitFor(std::uint64_t sequence, std::chrono::nanoseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return arrived_.wait_for(lock, timeout, [&] { return latest_ && *latest_ >= sequence; });
}

bool ControlHold::Current(std::uint64_t sequence, std::array<double, 2>* u) {
  std::lock_guard<std::mutex> lock(mutex_);
  *u = u_;
  return latest_ && *latest_ >= sequence;
}

ControlCounts ControlHold::counts() {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

}  // namespace mixing_tank
