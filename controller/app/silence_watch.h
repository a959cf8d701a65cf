#pragma once

#include <chrono>
#include <mutex>
#include <optional>

namespace neurodmc::controller {

/// Notices that a loop's plant stopped sending, without a DDS deadline (whose timer Fast DDS
/// reschedules on every sample; idl/README.md, "Why no endpoint sets a deadline"). The
/// thread that receives the loop's measurements notes each arrival, the watch learns the
/// sample period from their intervals, and the controller's main thread asks, a few times
/// a second at most, whether the loop has been silent for two periods (and at least
/// kMinimumSilence, so that a lockstep plant pausing for a moment is not a silence).
/// Thread-safe: one uncontended lock per call.
class SilenceWatch {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr Clock::duration kMinimumSilence = std::chrono::seconds(1);

  /// What an arrival changed.
  struct Arrival {
    /// It ended a silence that BecameSilent() reported, which lasted this long.
    std::optional<Clock::duration> silence_ended;
    /// SilentAt() had nothing and has a time now (the second arrival, or the first after a
    /// silence or a run's end): whoever sleeps until SilentAt() must look again.
    bool armed = false;
  };
  /// A measurement arrived at @p now.
  Arrival Arrived(Clock::time_point now);
  /// When the loop counts as silent if nothing arrives first: nothing before two arrivals,
  /// while a reported silence lasts, or after Stop().
  std::optional<Clock::time_point> SilentAt() const;
  /// True once per silence: when @p now has reached SilentAt().
  bool BecameSilent(Clock::time_point now);
  /// The plant ended its run: no silence is reported until measurements come again.
  void Stop();

  /// The sample period learned so far (zero before two arrivals).
  Clock::duration period() const;
  /// How long the loop has been without a measurement at @p now (zero before the first).
  Clock::duration SilentFor(Clock::time_point now) const;

 private:
  std::optional<Clock::time_point> SilentAtLocked() const;

  mutable std::mutex mutex_;
  std::optional<Clock::time_point> last_;  // the newest arrival
  Clock::duration period_{0};              // smoothed interval between arrivals
  bool reported_ = false;                  // a silence was reported and has not ended
  bool stopped_ = false;
};

}  // namespace neurodmc::controller
