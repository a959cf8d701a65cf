#include "controller/app/takeover_watch.h"

#include <stdexcept>
#include <string>

namespace neurodmc::controller {

TakeoverWatch::TakeoverWatch(Clock::duration timeout) : timeout_(timeout) {
  if (timeout <= Clock::duration::zero()) {
    throw std::invalid_argument("the takeover timeout must be positive, got " +
                                std::to_string(std::chrono::duration<double>(timeout).count()) +
                                " s");
  }
}

void TakeoverWatch::PrimaryAnswered(std::uint64_t sequence_number) {
  heard_primary_ = true;
  if (!primary_answered_ || sequence_number > *primary_answered_) {
    primary_answered_ = sequence_number;
  }
  if (!deadline_) return;
  if (*primary_answered_ >= awaited_) {
    deadline_.reset();  // its answer to the sample awaited, or to a later one
  } else {
    deadline_ = awaited_at_ + timeout_;  // it answered an earlier one: the newest's time runs
  }
}

bool TakeoverWatch::Await(std::uint64_t sequence_number, Clock::time_point now) {
  if (!heard_primary_) return false;
  if (primary_answered_ && *primary_answered_ >= sequence_number) return false;
  // A re-offer of the sample awaited keeps its deadline: the primary's time runs from the
  // first offer this standby saw.
  if (deadline_ && awaited_ == sequence_number) return true;
  awaited_ = sequence_number;
  awaited_at_ = now;
  // A later sample while an earlier one is awaited keeps the earlier deadline: the primary
  // is late already, and a timeout longer than a period must not push it on for ever.
  if (!deadline_) deadline_ = now + timeout_;
  return true;
}

void TakeoverWatch::NewRun() {
  primary_answered_.reset();
  deadline_.reset();
}

}  // namespace neurodmc::controller
