#pragma once

#include <Eigen/Core>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <utility>

#include "plant/app/control_hold.h"
#include "plant/app/run_clock.h"

namespace neurodmc::plant {

/// A ControlHold that a reader listener fills from its own thread (Fast DDS) while the
/// plant's thread waits on it: the hold's rules, a mutex and a condition variable, and the
/// arrival time of the held control (for a round-trip measurement).
class ControlMailbox {
 public:
  /// @p initial: the absolute MVs held until the first control comes (see ControlHold).
  explicit ControlMailbox(Eigen::VectorXd initial) : hold_(std::move(initial)) {}

  /// Offers a control (ControlHold::Put) that arrived at @p arrival, and wakes the waiter
  /// when it is held. Allocates nothing.
  ControlHold::Verdict Put(std::uint64_t sequence_number,
                           const Eigen::Ref<const Eigen::VectorXd>& u, RunTime arrival = {});

  /// Waits until the held control answers sample @p sequence_number, at most until
  /// @p deadline. Returns whether it does.
  bool WaitUntil(std::uint64_t sequence_number, RunTime deadline);

  /// Copies the held u into @p u (and its arrival time into @p arrival, if given); returns
  /// whether it answers sample @p sequence_number. Allocates nothing when *u has its size.
  bool Take(std::uint64_t sequence_number, Eigen::VectorXd* u, RunTime* arrival = nullptr);

  /// When the held control arrived (as given to Put).
  RunTime arrival() const;
  long malformed() const;
  long repeats() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable held_;
  ControlHold hold_;   // guarded by mutex_
  RunTime arrival_{};  // guarded by mutex_
};

}  // namespace neurodmc::plant
