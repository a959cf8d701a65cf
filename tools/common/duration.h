#pragma once

#include <chrono>

namespace neurodmc {

/// A time given in seconds (a command-line option, a period) as a duration for waits and
/// deadlines. Rounds toward zero to whole nanoseconds.
inline std::chrono::nanoseconds FromSeconds(double seconds) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(seconds));
}

/// A time point as seconds since its clock's epoch: the form the transport-free core takes
/// "now" in (time is an argument there, never read from a clock).
template <class Clock, class Duration>
double SecondsSinceEpoch(std::chrono::time_point<Clock, Duration> t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

}  // namespace neurodmc
