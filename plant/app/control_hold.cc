#include "plant/app/control_hold.h"

#include <utility>

namespace neurodmc::plant {

ControlHold::ControlHold(Eigen::VectorXd initial) : u_(std::move(initial)) {}

ControlHold::Verdict ControlHold::Put(std::uint64_t sequence_number,
                                      const Eigen::Ref<const Eigen::VectorXd>& u) {
  if (u.size() != u_.size() || !u.allFinite()) {
    ++malformed_;
    return Verdict::kMalformed;
  }
  if (newest_ && sequence_number < *newest_) {
    ++overtaken_;
    return Verdict::kOvertaken;
  }
  if (newest_ && sequence_number == *newest_) {
    ++repeats_;
    return Verdict::kRepeat;
  }
  u_ = u;  // the same length: no allocation
  newest_ = sequence_number;
  return Verdict::kHeld;
}

}  // namespace neurodmc::plant
