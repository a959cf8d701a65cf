#pragma once

// The latest control of the loop, held until the next one comes (zero-order hold), and the
// counts of controls that came late, never, or malformed. Filled by the DDS listener
// thread, read by the plant's loop.

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

namespace mixing_tank {

struct ControlCounts {
  std::uint64_t answered = 0;   // distinct samples a control answered
  std::uint64_t malformed = 0;  // wrong length or not finite: ignored
  std::uint64_t stale = 0;      // older than one already held: ignored
};

class ControlHold {
 public:
  explicit ControlHold(std::array<double, 2> initial) : u_(initial) {}

  // From the listener: the MVs u of the control answering sample `sequence`.
  void Put(std::uint64_t sequence, const std::vector<double>& u);

  // Waits up to `timeout` for a control answering `sequence` (or a later one).
  bool WaitFor(std::uint64_t sequence, std::chrono::nanoseconds timeout);

  // The held MVs, and whether they answer sample `sequence` (or a later one).
  bool Current(std::uint64_t sequence, std::array<double, 2>* u);

  ControlCounts counts();

 private:
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::array<double, 2> u_;
  std::optional<std::uint64_t> latest_;
  ControlCounts counts_;
};

}  // namespace mixing_tank
