#pragma once

#include <chrono>
#include <functional>
#include <thread>

namespace neurodmc::testing {

// Polls until the condition holds or the timeout passes. For events in another thread or
// process (a log line, a file, a row) that offer nothing to block on; always bounded.
inline bool WaitUntil(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace neurodmc::testing
