#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "control_action.h"
#include "controller/app/clocked_inputs.h"
#include "controller/app/controller_node.h"
#include "controller_status.h"
#include "learner/mlp.h"
#include "operator_command.h"

namespace neurodmc::controller {

/// What one loop of a controller process is set up with.
struct LoopSettings {
  std::string loop_id;
  std::string checkpoint;        ///< weight file written periodically and at exit; empty: none
  int checkpoint_every = 100;    ///< samples between checkpoints (0: only at exit)
  std::uint64_t reset_seed = 1;  ///< RESET_WEIGHTS re-initialises from this seed and scale
  double reset_scale = 0.01;
};

/// What a sample (or a tick) asks the shell to publish.
struct LoopOutcome {
  bool publish_control = false;
  bool publish_status = false;
  bool checkpoint_due = false;  ///< call QueueCheckpoint() once the messages are written
};

/// One loop of a controller process: its ControllerNode (DMC + network), in triggered or
/// clocked mode, its operator commands and its checkpoints. Thread-safe: the DDS listeners,
/// the clock and the main thread call it; its lock is never held while the shell writes.
class LoopInstance {
 public:
  /// @p clocked: the inputs of clocked mode; none: triggered (one step per measurement).
  LoopInstance(LoopSettings settings, ControllerNode node, std::optional<ClockedInputs> clocked);

  const std::string& loop_id() const { return settings_.loop_id; }

  /// A measurement / disturbance of this loop; @p now_s on the controller's clock. Triggered
  /// mode may step; clocked mode only keeps it (a bad one is reported in the status).
  LoopOutcome OnMeasurement(std::uint64_t sequence_number, double sample_time,
                            const Eigen::Ref<const Eigen::VectorXd>& values, double now_s,
                            neurodmc::ControlAction* control, neurodmc::ControllerStatus* status);
  LoopOutcome OnDisturbance(std::uint64_t sequence_number,
                            const Eigen::Ref<const Eigen::VectorXd>& values, double now_s,
                            neurodmc::ControlAction* control, neurodmc::ControllerStatus* status);
  /// Clocked mode: one step on the newest inputs, or the held MVs if one is missing or stale.
  LoopOutcome Tick(double now_s, neurodmc::ControlAction* control, neurodmc::ControllerStatus* status);

  /// false: a wrong length or a non-finite value (ignored).
  bool OnSetPoint(const Eigen::Ref<const Eigen::VectorXd>& values);
  void OnCommand(const neurodmc::OperatorCommand& command);

  /// Copies the weights for the main thread to write (no allocation, no I/O). If the writes
  /// are so far behind that the queue is full, it waits for room: no checkpoint is skipped.
  void QueueCheckpoint();
  /// Main thread: writes the oldest queued checkpoint, waiting up to @p timeout for one.
  /// Returns whether one was written (or failed to be).
  bool SavePendingCheckpoint(std::chrono::milliseconds timeout);
  /// Stops queueing (a waiting callback returns), writes what is queued, then the exit one.
  void SaveAtExit();

  /// Samples (and clocked ticks) answered so far.
  std::uint64_t handled() const;

 private:
  LoopOutcome Publish(const NodeOutput& out, double compute_us, neurodmc::ControlAction* control,
                      neurodmc::ControllerStatus* status);
  void Save(const std::string& path, const char* why);

  const LoopSettings settings_;
  mutable std::mutex mutex_;
  ControllerNode node_;
  std::optional<ClockedInputs> clocked_;
  bool holding_ = false;        // clocked: the last tick held the MVs
  std::uint64_t held_ticks_ = 0;  // clocked: ticks held in the current outage
  std::optional<std::uint64_t> last_command_;
  std::uint64_t handled_ = 0;
  int since_checkpoint_ = 0;
  // A ring of snapshots not yet written, guarded by mutex_; saving_ is the main thread's.
  static constexpr std::size_t kQueuedCheckpoints = 2;
  std::vector<learner::Mlp> snapshots_;
  std::vector<std::uint64_t> snapshot_samples_;
  std::size_t first_snapshot_ = 0;
  std::size_t queued_snapshots_ = 0;
  bool stopping_ = false;
  std::optional<learner::Mlp> saving_;
  std::condition_variable checkpoint_due_;
  std::condition_variable checkpoint_room_;
};

}  // namespace neurodmc::controller
