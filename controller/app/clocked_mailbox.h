#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <mutex>

#include "controller/clocked_inputs.h"

namespace neurodmc::controller {

/// What one clocked tick steps on: copies of the newest measurement and disturbance.
struct TickInputs {
  std::uint64_t sequence_number = 0;  ///< the measurement's (0 before the first one)
  double sample_time = 0.0;           ///< the measurement's
  Eigen::VectorXd measurement;
  Eigen::VectorXd disturbance;
};

/// Clocked mode's hand-over from the transport's threads to the clock: one slot per signal
/// holding the newest sample that ClockedInputs keeps, behind a lock held only to copy, so
/// that a listener never waits for a control step. Thread-safe.
class ClockedMailbox {
 public:
  explicit ClockedMailbox(ClockedInputs inputs);

  /// Offers a sample; kNone when it now fills its slot, else why it was refused (the slot
  /// keeps the sample it had). @p now_s: its arrival on the controller's clock.
  Rejection PutMeasurement(std::uint64_t sequence_number, double sample_time,
                           const Eigen::Ref<const Eigen::VectorXd>& values, double now_s);
  Rejection PutDisturbance(std::uint64_t sequence_number,
                           const Eigen::Ref<const Eigen::VectorXd>& values, double now_s);

  /// Whether a tick at @p now_s may step (kNone, kMissing or kStale, see ClockedInputs);
  /// copies what the slots hold into @p tick, whose vectors must be sized by MakeTickInputs().
  /// Allocates nothing.
  Rejection Read(double now_s, TickInputs* tick) const;

  /// Inputs of this mailbox's sizes, all zeros (allocates; call it once).
  TickInputs MakeTickInputs() const;

 private:
  mutable std::mutex mutex_;
  ClockedInputs inputs_;
};

}  // namespace neurodmc::controller
