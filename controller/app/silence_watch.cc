#include "controller/app/silence_watch.h"

#include <algorithm>

namespace neurodmc::controller {

SilenceWatch::Arrival SilenceWatch::Arrived(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  Arrival arrival;
  const bool was_armed = SilentAtLocked().has_value();
  if (reported_ && last_) arrival.silence_ended = now - *last_;
  if (last_ && !reported_ && !stopped_ && now > *last_) {
    // An exponential average over about eight intervals: a single late sample moves it
    // little, a change of period is followed within a few samples.
    const Clock::duration interval = now - *last_;
    period_ = period_ == Clock::duration::zero() ? interval : period_ + (interval - period_) / 8;
  }
  last_ = now;
  reported_ = false;
  stopped_ = false;
  arrival.armed = !was_armed && SilentAtLocked().has_value();
  return arrival;
}

std::optional<SilenceWatch::Clock::time_point> SilenceWatch::SilentAtLocked() const {
  if (!last_ || period_ == Clock::duration::zero() || reported_ || stopped_) return std::nullopt;
  return *last_ + std::max<Clock::duration>(2 * period_, kMinimumSilence);
}

std::optional<SilenceWatch::Clock::time_point> SilenceWatch::SilentAt() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return SilentAtLocked();
}

bool SilenceWatch::BecameSilent(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::optional<Clock::time_point> at = SilentAtLocked();
  if (!at || now < *at) return false;
  reported_ = true;
  return true;
}

void SilenceWatch::Stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  stopped_ = true;
}

SilenceWatch::Clock::duration SilenceWatch::period() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return period_;
}

SilenceWatch::Clock::duration SilenceWatch::SilentFor(Clock::time_point now) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_ ? now - *last_ : Clock::duration::zero();
}

}  // namespace neurodmc::controller
