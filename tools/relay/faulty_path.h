#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "tools/relay/fault_schedule.h"
#include "tools/relay/fault_spec.h"
#include "tools/relay/path_counters.h"

namespace neurodmc::relay {

/// One direction of one topic through the relay: each sample offered meets the fault its
/// schedule draws, and what is to go out now is handed to a send function, in order. A held
/// sample (reordered or delayed) goes out right after the sample that makes it due, so it
/// arrives behind the ones that overtook it. Transport-free: T is any copyable sample.
///
/// Memory is bounded: at most `capacity` samples are held; one more to hold is sent at once
/// (counted in `overflowed`). Not thread-safe: the caller serialises the calls of a path
/// (and keeps its writes in the order they are handed over).
template <class T>
class FaultyPath {
 public:
  static constexpr std::size_t kDefaultCapacity = 64;

  /// @p spec must be valid (Validate).
  FaultyPath(const FaultSpec& spec, std::uint64_t stream, std::size_t capacity = kDefaultCapacity)
      : schedule_(spec, stream), capacity_(capacity) {
    held_.reserve(capacity_);
  }

  /// A sample arrived. Calls send(const T&) → bool (false: the far side refused) for each
  /// sample to go out now, in order: this one (unless dropped or held), then the held ones it
  /// made due. Returns this sample's fate.
  template <class Send>
  Fate Offer(const T& sample, Send&& send) {
    ++counters_.received;
    if (blackout_) {
      ++counters_.blacked_out;
      return Fate::kDrop;
    }
    const Fate fate = schedule_.Next();
    const std::size_t older = held_.size();  // the held ones this arrival overtakes
    switch (fate) {
      case Fate::kForward:
        Send1(sample, send);
        break;
      case Fate::kDrop:
        ++counters_.dropped;
        break;
      case Fate::kDuplicate:
        Send1(sample, send);
        Send1(sample, send);
        ++counters_.duplicated;
        break;
      case Fate::kReorder:
      case Fate::kDelay:
        if (held_.size() < capacity_) {
          held_.push_back({sample, schedule_.HoldFor(fate)});
          ++(fate == Fate::kReorder ? counters_.reordered : counters_.delayed);
        } else {
          ++counters_.overflowed;
          Send1(sample, send);
        }
        break;
    }
    // A dropped sample passed too: the held ones behind it are as far overtaken.
    ReleaseDue(older, send);
    return fate;
  }

  /// Sends every held sample now, oldest first (the stream ends: nothing will overtake them).
  template <class Send>
  void Flush(Send&& send) {
    for (Held& h : held_) Send1(h.sample, send);
    held_.clear();
  }

  /// While on, the path forwards nothing: every sample offered is lost, and so are the ones
  /// held when it starts (counted in `blacked_out`).
  void SetBlackout(bool on) {
    if (on && !blackout_) {
      counters_.blacked_out += held_.size();
      held_.clear();
    }
    blackout_ = on;
  }
  bool blackout() const { return blackout_; }

  const PathCounters& counters() const { return counters_; }
  /// Samples held back now.
  std::size_t held() const { return held_.size(); }

 private:
  struct Held {
    T sample;
    int remaining;  // samples still to overtake it
  };

  template <class Send>
  void Send1(const T& sample, Send& send) {
    if (send(sample)) {
      ++counters_.sent;
    } else {
      ++counters_.write_failures;
    }
  }

  // The first @p older held samples were overtaken once more; those now due go out, oldest
  // first.
  template <class Send>
  void ReleaseDue(std::size_t older, Send& send) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < held_.size(); ++i) {
      if (i < older && --held_[i].remaining <= 0) {
        Send1(held_[i].sample, send);
      } else {
        if (kept != i) held_[kept] = std::move(held_[i]);
        ++kept;
      }
    }
    held_.erase(held_.begin() + static_cast<std::ptrdiff_t>(kept), held_.end());
  }

  FaultSchedule schedule_;
  const std::size_t capacity_;
  std::vector<Held> held_;
  PathCounters counters_;
  bool blackout_ = false;
};

}  // namespace neurodmc::relay
