#pragma once

#include <Eigen/Core>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "controller/app/clocked_mailbox.h"
#include "controller/app/loop_command.h"
#include "controller/app/loop_report.h"
#include "controller/clocked_inputs.h"
#include "controller/controller_node.h"
#include "learner/mlp.h"

namespace neurodmc::controller {

/// What one loop of a controller process is set up with.
struct LoopSettings {
  std::string loop_id;
  std::string checkpoint;        ///< weight file written periodically and at exit; empty: none
  int checkpoint_every = 100;    ///< samples between checkpoints (0: only at exit)
  std::uint64_t reset_seed = 1;  ///< RESET_WEIGHTS re-initialises from this seed and scale
  double reset_scale = 0.01;
  /// Runs beside the controller that drives the loop and never drives it (--standby).
  bool standby = false;
};

/// One loop of a controller process: its ControllerNode (DMC + network), in triggered or
/// clocked mode, its operator commands and its checkpoints. Thread-safe: the transport's
/// threads, the clock and the main thread call it. Its answers are copied into a LoopReport
/// under its lock, so that the caller publishes them with no lock held.
class LoopInstance {
 public:
  /// @p clocked: the inputs of clocked mode; none: triggered (one step per measurement).
  LoopInstance(LoopSettings settings, ControllerNode node, std::optional<ClockedInputs> clocked);

  const std::string& loop_id() const { return settings_.loop_id; }

  /// A measurement / disturbance of this loop; @p now_s on the controller's clock. Triggered
  /// mode may step; clocked mode only hands it to the mailbox (a bad one is logged).
  /// Returns true when @p report holds an answer to publish. Allocates nothing once warmed up.
  /// @p applied_u: the readback (empty: none); clocked loops do not use it.
  [[nodiscard]] bool OnMeasurement(std::uint64_t sequence_number, double sample_time,
                                   const Eigen::Ref<const Eigen::VectorXd>& values,
                                   const Eigen::Ref<const Eigen::VectorXd>& applied_u, double now_s,
                                   LoopReport* report);
  [[nodiscard]] bool OnDisturbance(std::uint64_t sequence_number,
                                   const Eigen::Ref<const Eigen::VectorXd>& values, double now_s,
                                   LoopReport* report);
  /// Clocked mode: one step on the newest inputs, or the held MVs if one is missing or stale.
  /// Returns true (an answer) in clocked mode, false in triggered mode.
  [[nodiscard]] bool Tick(double now_s, LoopReport* report);

  /// false: a wrong length or a non-finite value (ignored).
  bool OnSetPoint(const Eigen::Ref<const Eigen::VectorXd>& values);
  void OnCommand(const LoopCommand& command);
  /// The plant ended its run (ControllerNode::EndRun).
  void OnRunEnded();
  /// Another controller answers this loop (a status from writer @p other, @p other_samples
  /// answered; @p own: this controller's writer). One controller per loop: the one that has
  /// answered fewer samples (on a tie, the greater writer id) stops driving it; the other
  /// says so once per writer. Returns true when this loop has just stopped driving.
  bool OnOtherController(const std::string& other, std::uint64_t other_samples,
                         const std::string& own);
  /// Whether it answers its samples: not as a standby, nor once another controller drives.
  bool drives() const { return drives_.load(); }
  bool standby() const { return settings_.standby; }

  /// Copies the weights for the main thread to write (no allocation, no I/O). If the writes
  /// are so far behind that the queue is full, it waits for room: no checkpoint is skipped.
  void QueueCheckpoint();
  /// Main thread: writes the oldest queued checkpoint. Returns false when none was queued.
  bool SavePendingCheckpoint();
  /// Stops queueing: a QueueCheckpoint() waiting for room returns, later ones do nothing
  /// (the exit checkpoint follows).
  void StopCheckpoints();
  /// Stops queueing, writes what is queued, then the exit checkpoint.
  void SaveAtExit();

  /// Samples (and clocked ticks) answered so far.
  std::uint64_t handled() const;

 private:
  bool Answer(const NodeOutput& out, double compute_us, LoopReport* report);
  void Save(const std::string& path, const char* why);

  const LoopSettings settings_;
  mutable std::mutex mutex_;
  ControllerNode node_;
  std::optional<ClockedMailbox> mailbox_;  // engaged in clocked mode; fixed after construction
  TickInputs tick_;                        // clocked: the inputs of the current tick
  bool holding_ = false;                   // clocked: the last tick held the MVs
  std::uint64_t held_ticks_ = 0;           // clocked: ticks held in the current outage
  std::optional<std::uint64_t> last_command_;
  std::atomic<bool> drives_;
  std::set<std::string> other_controllers_;  // the writers already reported, under mutex_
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
  std::condition_variable checkpoint_room_;
};

}  // namespace neurodmc::controller
