#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

namespace neurodmc::replay {

/// What came back to a replay: the first control of each sample, as it came (the
/// comparison judges it, so a malformed one is kept too), and the newest sample answered by
/// a control or by a status. As in plant::ControlHold, the first answer to a sample is the
/// one that counts: a repeat (the answer to a re-offered sample) is counted and dropped.
/// Thread-safe: the reader listeners put, the replay's thread waits.
class ReplayInbox {
 public:
  using TimePoint = std::chrono::steady_clock::time_point;

  void PutControl(std::uint64_t sequence_number, const std::vector<double>& u);
  void PutStatus(std::uint64_t sequence_number);

  /// Whether sample @p sequence_number (or a later one) is answered: by a control, or when
  /// @p status_answers also by a status.
  bool Answered(std::uint64_t sequence_number, bool status_answers) const;
  /// Waits for Answered(...) until @p deadline. Returns whether it is.
  bool WaitForAnswer(std::uint64_t sequence_number, bool status_answers, TimePoint deadline);

  /// The first control that answered sample @p sequence_number.
  std::optional<std::vector<double>> Control(std::uint64_t sequence_number) const;
  /// Controls for a sample already answered by a control.
  std::size_t repeats() const;

 private:
  bool AnsweredLocked(std::uint64_t sequence_number, bool status_answers) const;

  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::map<std::uint64_t, std::vector<double>> controls_;  // the first of each sample
  std::optional<std::uint64_t> newest_control_, newest_status_;
  std::size_t repeats_ = 0;
};

}  // namespace neurodmc::replay
