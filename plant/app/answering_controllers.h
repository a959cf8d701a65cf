#pragma once

#include <fastdds/rtps/common/InstanceHandle.h>

#include <mutex>
#include <optional>

namespace neurodmc::plant {

/// The controllers that answer one loop, told apart by their ControlAction writers. One
/// controller per loop: with two, the plant would apply whichever control came last.
/// Thread-safe (the reader's listener threads); allocates nothing.
class AnsweringControllers {
 public:
  /// Notes the writer of a control. Returns true once: when a second writer is first seen.
  bool Note(const eprosima::fastrtps::rtps::InstanceHandle_t& writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!first_) {
      first_ = writer;
      return false;
    }
    if (writer == *first_ || second_seen_) return false;
    second_seen_ = true;
    return true;
  }
  /// The first writer seen (none before the first control).
  std::optional<eprosima::fastrtps::rtps::InstanceHandle_t> first() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return first_;
  }

 private:
  mutable std::mutex mutex_;
  std::optional<eprosima::fastrtps::rtps::InstanceHandle_t> first_;
  bool second_seen_ = false;
};

}  // namespace neurodmc::plant
