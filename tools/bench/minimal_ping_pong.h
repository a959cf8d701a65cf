#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DataWriter;
class DataReader;
}  // namespace eprosima::fastdds::dds

namespace neurodmc::bench {

/// The honest anchor of neurodmc-bench-loop: the smallest Fast DDS ping-pong, with nothing
/// of ours in it. Default participant (shared memory and UDPv4), default QoS on every entity
/// except that the readers ask for RELIABLE (a writer's default; a reader's is BEST_EFFORT),
/// one small message each way (a Measurement with one value, on topics of their own), and
/// the pong written from the ping reader's listener.
class MinimalPingPong {
 public:
  enum class Side { kPing, kPong };
  /// @throws std::runtime_error when Fast DDS refuses an entity.
  MinimalPingPong(int domain, Side side);
  ~MinimalPingPong();
  MinimalPingPong(const MinimalPingPong&) = delete;
  MinimalPingPong& operator=(const MinimalPingPong&) = delete;

  /// Whether the writer and the reader have each matched the other side.
  bool Matched() const;
  /// Ping side: writes ping @p k and waits (at most @p timeout) for pong @p k; the round
  /// trip in µs (from just before the write to the start of the pong's listener, as the
  /// loop's round trip is timed), or nothing on a timeout or a failed write.
  std::optional<double> RoundTrip(std::uint64_t k, std::chrono::nanoseconds timeout);
  /// Pong side: how many pings were answered.
  std::uint64_t answered() const;

 private:
  class Listener;
  void OnSample(std::uint64_t k);

  const Side side_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::unique_ptr<Listener> listener_;
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::optional<std::uint64_t> newest_;  // ping: the newest pong; guarded by mutex_
  std::chrono::steady_clock::time_point newest_arrival_;  // ping: when it came; guarded
  std::uint64_t answered_ = 0;                            // pong: guarded by mutex_
};

}  // namespace neurodmc::bench
