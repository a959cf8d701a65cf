#pragma once

#include <chrono>
#include <cstdint>
#include <optional>

namespace neurodmc::controller {

/// A hot standby's watch on the controller that drives its loop (triggered mode). The standby
/// steps every sample as the primary does; for each answer it has computed it waits for the
/// primary's answer to the same sample, and it is time to take over when that has not come
/// within the timeout. The primary's answers and the standby's own may come in either order.
///
/// It takes over only a primary it has heard answer (a standby that starts beside a primary
/// still listening, --listen, must not answer for it), and never for a sample the primary has
/// answered, or a later one. Pure: time is an argument, no clock, no lock (the loop's lock
/// guards it); allocates nothing.
class TakeoverWatch {
 public:
  using Clock = std::chrono::steady_clock;

  /// @throws std::invalid_argument for a timeout that is not positive.
  explicit TakeoverWatch(Clock::duration timeout);

  /// The primary answered sample @p sequence_number (a control of another writer).
  void PrimaryAnswered(std::uint64_t sequence_number);
  /// The standby has its own answer to sample @p sequence_number at @p now. Returns true when
  /// it must wait for the primary's (the deadline is armed), false when the primary answered
  /// that sample or a later one already, or no primary has been heard yet. While an earlier
  /// sample is awaited its deadline stays; the answer taken over is then the newest.
  bool Await(std::uint64_t sequence_number, Clock::time_point now);
  /// Whether the answer awaited is overdue at @p now: the standby takes over.
  bool Overdue(Clock::time_point now) const { return deadline_ && now >= *deadline_; }
  /// When the awaited answer becomes overdue; none while nothing is awaited.
  std::optional<Clock::time_point> deadline() const { return deadline_; }
  /// The sample awaited; none while nothing is awaited.
  std::optional<std::uint64_t> awaited() const {
    return deadline_ ? std::optional<std::uint64_t>(awaited_) : std::nullopt;
  }
  /// The newest sample the primary answered; none before its first answer.
  std::optional<std::uint64_t> primary_answered() const { return primary_answered_; }
  /// A new run (sequence numbers start again at 0): the primary's answers of the last run
  /// are forgotten, the primary is still known.
  void NewRun();
  /// Nothing awaited any more (the standby took over, or stands down to a new primary).
  void Clear() { deadline_.reset(); }

 private:
  Clock::duration timeout_;
  std::optional<std::uint64_t> primary_answered_;
  bool heard_primary_ = false;
  std::uint64_t awaited_ = 0;       // the newest sample awaited
  Clock::time_point awaited_at_{};  // when the standby had its own answer to it
  std::optional<Clock::time_point> deadline_;
};

}  // namespace neurodmc::controller
