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
  // Its answer to the sample awaited, or to a later one (it went on without this one).
  if (deadline_ && *primary_answered_ >= awaited_) deadline_.reset();
}

bool TakeoverWatch::Await(std::uint64_t sequence_number, Clock::time_point now) {
  if (!heard_primary_) return false;
  if (primary_answered_ && *primary_answered_ >= sequence_number) return false;
  // A re-offer of the sample awaited keeps its deadline: the primary's time runs from the
  // first offer this standby saw.
  if (deadline_ && awaited_ == sequence_number) return true;
  awaited_ = sequence_number;
  deadline_ = now + timeout_;
  return true;
}

void TakeoverWatch::NewRun() {
  primary_answered_.reset();
  deadline_.reset();
}

}  // namespace neurodmc::controller
