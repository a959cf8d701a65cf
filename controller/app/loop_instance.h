#pragma once

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "controller/app/clocked_mailbox.h"
#include "controller/app/loop_command.h"
#include "controller/app/loop_report.h"
#include "controller/app/other_controller_status.h"
#include "controller/app/silence_watch.h"
#include "controller/app/takeover_watch.h"
#include "controller/clocked_inputs.h"
#include "controller/controller_node.h"
#include "learner/mlp.h"
#include "learner/weight_file.h"

namespace neurodmc::controller {

/// What one loop of a controller process is set up with.
struct LoopSettings {
  std::string loop_id;
  /// The checkpoint file (the weights and the node's memory, controller_checkpoint.h),
  /// written periodically, on SAVE_WEIGHTS and at exit; empty: none.
  std::string checkpoint;
  /// Samples stepped between periodic checkpoints (0: only at exit). 1: every sample used,
  /// written on the control path before its answer is published, so that a restart after
  /// kill -9 goes on exactly where the killed controller was (see LoopInstance).
  int checkpoint_every = 100;
  std::uint64_t reset_seed = 1;  ///< RESET_WEIGHTS re-initialises from this seed and scale
  double reset_scale = 0.01;
  /// A hot standby (--standby): follows the controller that drives the loop, stepping every
  /// sample as it does and publishing nothing, and takes over when an answer of the primary
  /// has not come within takeover_timeout (see LoopInstance).
  bool standby = false;
  /// The MVs' names, for the learning watch's log lines (empty: numbered from 1).
  std::vector<std::string> mv_names;
  /// The CVs' names, for the log lines of bad readings (empty: numbered from 1).
  std::vector<std::string> cv_names;
  /// How long a hot standby waits for the primary's answer to a sample it has answered itself.
  std::chrono::steady_clock::duration takeover_timeout = std::chrono::milliseconds(50);
};

/// One loop of a controller process: its ControllerNode (DMC + network), in triggered or
/// clocked mode, its operator commands and its checkpoints. Thread-safe: the transport's
/// threads, the clock and the main thread call it. Its answers are copied into a LoopReport
/// under its lock, so that the caller publishes them with no lock held.
///
/// A checkpoint is of the node as it is between two samples, under the lock: the state after
/// its last used sample k was answered (answer computed; published or not). A controller
/// restarted from it answers a re-offer of k with the same control and steps k+1 as this one
/// would. What it cannot know are the samples answered after the checkpoint was taken: the
/// plant has moved past them. Hence --checkpoint-every 1, which writes every sample's
/// checkpoint before its answer goes out: a lockstep plant then either re-offers k (killed
/// before the answer) or sends k+1 (after), and the restart is exact.
///
/// Stale samples (triggered mode): until it has used a sample, a loop drops every sample
/// below its floor: the last sample of the checkpoint it was restored from, raised to the
/// newest measurement offered while the application listened (NoteListening). A writer that
/// keeps history re-sends old samples to a new reader; the plant's live one is the newest.
/// Sample 0 offered twice below the floor (a measurement or a disturbance) is a new run (a
/// plant re-offers it until answered, a history holds it once): the loop then forgets the
/// old sequence (ControllerNode::EndRun) and keeps its memory.
///
/// Hot standby (triggered mode): a loop that follows steps every sample exactly as the
/// controller that drives it (the same inputs in the same order: the same DMC state and
/// weights), publishes nothing, and watches the driver's statuses (TakeoverWatch): when the
/// driver's answer to a sample it has answered itself has not come within the takeover
/// timeout, it takes over (TakeOverIfOverdue): it publishes its own answer to that sample and
/// drives from then on, at the driver's drive_term + 1. A driving loop that hears a status of
/// a greater term stands down and follows (an old primary that was only stalled). It compares
/// each of the driver's steps with its own (ΔU_m, ΔU_d, d̂) and warns once when they differ.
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
  /// Another controller answers this loop (its status @p other; @p own: this controller's
  /// writer). One controller per loop: the greater drive_term drives, and a driving loop
  /// that hears a greater one stands down and follows; at equal terms the one that has
  /// answered fewer samples (on a tie, the greater writer id) stops driving; the other says
  /// so once per writer. A loop that follows feeds its TakeoverWatch. Returns true when this
  /// loop has just stopped driving without following (the process may exit).
  bool OnOtherController(const OtherControllerStatus& other, const std::string& own);
  /// Whether it answers its samples: not while it follows, nor once another controller drives.
  bool drives() const { return drives_.load(); }
  /// Whether it follows another controller as a hot standby (steps, publishes nothing).
  bool standby() const { return follows_.load(); }
  /// A follower whose awaited answer is overdue at @p now takes over: it drives from now on,
  /// and @p report holds its answer to that sample, to publish. False otherwise.
  bool TakeOverIfOverdue(std::chrono::steady_clock::time_point now, LoopReport* report);
  /// When a follower's awaited answer becomes overdue; none while nothing is awaited.
  std::optional<std::chrono::steady_clock::time_point> takeover_deadline() const;
  /// The term this loop drives at (ControllerStatus.drive_term).
  std::uint32_t drive_term() const;
  /// The largest difference seen between the driver's step and this follower's (ΔU_m, ΔU_d,
  /// d̂), and how many steps were compared.
  double follow_error() const;
  std::uint64_t steps_compared() const;

  /// A measurement offered while the application listens before it drives the loop (the
  /// sample is not used): raises the floor below which samples are stale (see above).
  void NoteListening(std::uint64_t sequence_number);

  /// A measurement of this loop arrived (any thread that receives them): the silence
  /// watch learns the period, and says so when a silence ends. True when the main thread
  /// must look again (SilenceWatch::Arrival::armed).
  bool NoteArrival(SilenceWatch::Clock::time_point now);
  /// The main thread's look: warns once when the loop has been silent for two sample
  /// periods (SilenceWatch). Returns when to look again (nothing: no silence to wait for).
  std::optional<SilenceWatch::Clock::time_point> CheckSilence(SilenceWatch::Clock::time_point now);
  /// How many silences CheckSilence() has reported.
  std::uint64_t silences() const { return silences_.load(); }

  /// After the answer to a sample is published: the learner's work that the next sample
  /// does not change is done now (ControllerNode::PrepareNextStep), off the answer's path.
  void PrepareNextSample();

  /// Asks the main thread for a periodic checkpoint: a flag, no copy, no allocation, no I/O.
  void QueueCheckpoint();
  /// Main thread: if one was asked for, copies the weights and the node's memory under the
  /// loop's lock (the newest state: later requests coalesce) and writes them without it.
  /// Returns false when none was asked for.
  bool SavePendingCheckpoint();
  /// Stops periodic checkpoints (the exit checkpoint follows).
  void StopCheckpoints();
  /// Stops periodic checkpoints, then writes the exit checkpoint.
  void SaveAtExit();

  /// Samples (and clocked ticks) answered so far.
  std::uint64_t handled() const;
  /// A copy of the network's weights as they are now, under the loop's lock (none without a
  /// learner): for tests and the fuzzers, which check what an input did to them.
  std::optional<learner::Mlp> CopyNetwork() const;

 private:
  bool Answer(const NodeOutput& out, double compute_us, LoopReport* report);
  // The learning watch's part of an answer: its warnings and the scales into @p report, and
  // a log line for each warning that started or cleared at this step (mutex_ held).
  void ReportWatch(const NodeOutput& out, LoopReport* report);
  // Each CV's state into @p report, and a log line for each CV whose state changed at this
  // sample (mutex_ held).
  void ReportCvStates(const NodeOutput& out, LoopReport* report);
  // Writes a checkpoint of the node now (mutex_ held); @p why for the log (null: no line).
  void Save(const std::string& path, const char* why,
            learner::Durability durability = learner::Durability::kSynced);
  // Whether sample @p sequence_number is below the floor (mutex_ held; see the class).
  bool Stale(std::uint64_t sequence_number, bool measurement);
  // A follower's answer (mutex_ held): compared with the driver's, and awaited.
  void Follow(LoopReport* report);
  // Compares the driver's step and this follower's when both are of one sample (mutex_ held).
  void CompareSteps();
  bool checkpoints() const {
    return !settings_.checkpoint.empty() && node_.controller().has_learner();
  }

  const LoopSettings settings_;
  mutable std::mutex mutex_;
  ControllerNode node_;
  std::optional<ClockedMailbox> mailbox_;  // engaged in clocked mode; fixed after construction
  SilenceWatch silence_;                   // thread-safe on its own
  std::atomic<std::uint64_t> silences_{0};
  TickInputs tick_;               // clocked: the inputs of the current tick
  bool holding_ = false;          // clocked: the last tick held the MVs
  std::uint64_t held_ticks_ = 0;  // clocked: ticks held in the current outage
  std::optional<std::uint64_t> last_command_;
  std::atomic<bool> drives_;
  std::atomic<bool> follows_;
  std::set<std::string> other_controllers_;  // the writers already reported, under mutex_
  std::vector<CvState> reported_cv_states_;  // each CV's state as last reported, under mutex_
  // Hot standby, under mutex_ (see the class).
  TakeoverWatch watch_;
  LoopReport pending_;              // the follower's answer awaited
  std::uint32_t term_ = 0;          // the term this loop drives at
  std::uint32_t driver_term_ = 0;   // the greatest term heard from another controller
  std::uint64_t took_over_at_ = 0;  // the first sample answered after taking over
  std::string driver_;              // the writer of the driver heard last
  // The newest step of each, for the comparison: sequence number, ΔU_m, ΔU_d, d̂ in a row.
  std::optional<std::uint64_t> own_step_, driver_step_;
  std::vector<double> own_values_, driver_values_;
  double follow_error_ = 0.0;
  std::uint64_t steps_compared_ = 0;
  bool out_of_step_ = false;  // said once
  std::uint64_t handled_ = 0;
  int since_checkpoint_ = 0;
  bool checkpoint_asked_ = false;  // a periodic checkpoint is due, under mutex_
  bool stopping_ = false;
  // The main thread's copies for a periodic checkpoint, filled under mutex_ and written
  // without it (the network of its shapes: no allocation).
  std::optional<learner::Mlp> saving_;
  NodeMemory saving_memory_;
  // Stale samples, under mutex_ (see the class).
  std::optional<std::uint64_t> floor_;
  bool used_a_sample_ = false;
  std::uint64_t stale_ = 0;
  int zero_measurements_ = 0;  // offers of sample 0 below the floor
  int zero_disturbances_ = 0;
};

}  // namespace neurodmc::controller
