#pragma once

// Helpers shared by the idl/ tests: samples with exact (and awkward) values, and a bounded
// wait. The domain and the loop id of each test process: tests/support/test_domain.h.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "idl/types.h"
#include "tests/support/wire_samples.h"

namespace neurodmc::dds::testing {

// The longest loop id the wire allows (string<64>).
inline std::string LongLoopId() { return std::string(64, 'x'); }

// Doubles that a lossy or reordering serialisation would not carry through unchanged.
inline std::vector<double> AwkwardValues(int k) {
  return {0.1 * k,
          -0.0,
          1.0 / 3.0,
          std::numeric_limits<double>::denorm_min(),
          std::numeric_limits<double>::max(),
          -std::numeric_limits<double>::infinity(),
          std::nextafter(1.0, 2.0),
          static_cast<double>(k)};
}

inline neurodmc::Measurement MakeMeasurement(const std::string& loop, std::uint64_t k) {
  return neurodmc::testing::WireMeasurement(loop, k, 0.5 * static_cast<double>(k),
                                            AwkwardValues(static_cast<int>(k)));
}

inline neurodmc::Disturbance MakeDisturbance(const std::string& loop, std::uint64_t k) {
  return neurodmc::testing::WireDisturbance(loop, k, 0.25 * static_cast<double>(k),
                                            {-1.5, static_cast<double>(k), 1e-300});
}

inline neurodmc::ControlAction MakeControlAction(const std::string& loop, std::uint64_t k) {
  return neurodmc::testing::WireControlAction(loop, k, 1.0 * static_cast<double>(k), {0.125, -2.0},
                                              {1e-9 * static_cast<double>(k), 3.0},
                                              {0.125 + 1e-9 * static_cast<double>(k), 1.0});
}

inline neurodmc::ControllerStatus MakeControllerStatus(const std::string& loop, std::uint64_t k) {
  neurodmc::ControllerStatus s = neurodmc::testing::WireStatus(
      loop, k, 2.0 * static_cast<double>(k),
      {{0.01, -0.02}, {-0.003, static_cast<double>(k)}, {0.5, -0.5, 1.0 / 7.0}, {}});
  s.learning(k % 2 == 0);
  s.auto_mode(k % 3 != 0);
  s.training_error(1.0 / (1.0 + static_cast<double>(k)));
  s.compute_time_us(12.75);
  s.samples(k + 1);
  s.rejected(k / 2);
  s.late(std::numeric_limits<std::uint64_t>::max() - k);
  return s;
}

inline neurodmc::SetPoint MakeSetPoint(const std::string& loop, std::uint64_t k) {
  return neurodmc::testing::WireSetPoint(loop, 10.0 * static_cast<double>(k),
                                         {0.96 + 0.001 * static_cast<double>(k), 0.02});
}

inline neurodmc::OperatorCommand MakeOperatorCommand(const std::string& loop, std::uint64_t k) {
  neurodmc::OperatorCommand c;
  c.loop_id(loop);
  c.id(k);
  c.command(static_cast<neurodmc::CommandKind>(k % 6));
  c.argument(k % 2 == 0 ? std::string() : "weights-" + std::to_string(k) + ".json");
  return c;
}

// MakeSample<T>(loop, k) for typed tests.
template <class T>
T MakeSample(const std::string& loop, std::uint64_t k);
template <>
inline neurodmc::Measurement MakeSample(const std::string& l, std::uint64_t k) {
  return MakeMeasurement(l, k);
}
template <>
inline neurodmc::Disturbance MakeSample(const std::string& l, std::uint64_t k) {
  return MakeDisturbance(l, k);
}
template <>
inline neurodmc::ControlAction MakeSample(const std::string& l, std::uint64_t k) {
  return MakeControlAction(l, k);
}
template <>
inline neurodmc::ControllerStatus MakeSample(const std::string& l, std::uint64_t k) {
  return MakeControllerStatus(l, k);
}
template <>
inline neurodmc::SetPoint MakeSample(const std::string& l, std::uint64_t k) {
  return MakeSetPoint(l, k);
}
template <>
inline neurodmc::OperatorCommand MakeSample(const std::string& l, std::uint64_t k) {
  return MakeOperatorCommand(l, k);
}

// A collection filled from DDS threads and waited on, with a bound, from the test thread.
template <class T>
class Inbox {
 public:
  void Push(const T& value) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      items_.push_back(value);
    }
    cv_.notify_all();
  }
  // Waits until @p n items have arrived; false on timeout.
  bool WaitFor(std::size_t n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return items_.size() >= n; });
  }
  // Waits until pred(items) holds; false on timeout.
  template <class Pred>
  bool WaitUntil(Pred pred, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return pred(items_); });
  }
  std::vector<T> items() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return items_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<T> items_;
};

}  // namespace neurodmc::dds::testing
