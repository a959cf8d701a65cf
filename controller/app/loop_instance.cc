#include "controller/app/loop_instance.h"

#include <spdlog/spdlog.h>

#include "controller/app/control_adapter.h"
#include "learner/weight_file.h"

namespace neurodmc::controller {
namespace {

using Clock = std::chrono::steady_clock;

double MicrosecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

}  // namespace

LoopInstance::LoopInstance(LoopSettings settings, ControllerNode node,
                           std::optional<ClockedInputs> clocked)
    : settings_(std::move(settings)), node_(std::move(node)), clocked_(std::move(clocked)) {
  // The periodic checkpoints' copies of the network, made now so that the control path's
  // copy allocates nothing (same shapes).
  if (!settings_.checkpoint.empty() && settings_.checkpoint_every > 0 &&
      node_.controller().has_learner()) {
    snapshots_.assign(kQueuedCheckpoints, node_.controller().learner().network());
    snapshot_samples_.assign(kQueuedCheckpoints, 0);
    saving_.emplace(node_.controller().learner().network());
  }
}

LoopOutcome LoopInstance::Publish(const NodeOutput& out, double compute_us, neurodmc::ControlAction* control,
                                  neurodmc::ControllerStatus* status) {
  if (out.rejection != Rejection::kNone && out.rejection != Rejection::kStale &&
      out.rejection != Rejection::kMissing) {
    spdlog::warn("loop '{}': measurement {} rejected: {}{}", settings_.loop_id, out.sequence_number,
                 ToString(out.rejection), out.publish_control ? " (MVs held)" : "");
  }
  LoopOutcome outcome;
  outcome.publish_control = out.publish_control;
  outcome.publish_status = true;
  if (out.publish_control) FillControlAction(out, settings_.loop_id, control);
  FillControllerStatus(out, node_, settings_.loop_id, compute_us, status);
  ++handled_;
  if (out.stepped) {
    ++since_checkpoint_;
    outcome.checkpoint_due =
        settings_.checkpoint_every > 0 && since_checkpoint_ >= settings_.checkpoint_every;
  }
  return outcome;
}

LoopOutcome LoopInstance::OnMeasurement(std::uint64_t sequence_number, double sample_time,
                                        const Eigen::Ref<const Eigen::VectorXd>& values,
                                        double now_s, neurodmc::ControlAction* control,
                                        neurodmc::ControllerStatus* status) {
  std::lock_guard<std::mutex> lock(mutex_);
  const Clock::time_point start = Clock::now();
  if (clocked_) {
    const Rejection why = clocked_->OnMeasurement(sequence_number, sample_time, values, now_s);
    if (why == Rejection::kNone) return {};
    spdlog::warn("loop '{}': measurement {} not kept: {}", settings_.loop_id, sequence_number,
                 ToString(why));
    return {};
  }
  const std::optional<NodeOutput> out = node_.OnMeasurement(sequence_number, sample_time, values);
  if (!out) return {};
  return Publish(*out, MicrosecondsSince(start), control, status);
}

LoopOutcome LoopInstance::OnDisturbance(std::uint64_t sequence_number,
                                        const Eigen::Ref<const Eigen::VectorXd>& values,
                                        double now_s, neurodmc::ControlAction* control,
                                        neurodmc::ControllerStatus* status) {
  std::lock_guard<std::mutex> lock(mutex_);
  const Clock::time_point start = Clock::now();
  if (clocked_) {
    const Rejection why = clocked_->OnDisturbance(sequence_number, values, now_s);
    if (why != Rejection::kNone) {
      spdlog::warn("loop '{}': disturbance {} not kept: {}", settings_.loop_id, sequence_number,
                   ToString(why));
    }
    return {};
  }
  const std::optional<NodeOutput> out = node_.OnDisturbance(sequence_number, values);
  if (!out) return {};
  return Publish(*out, MicrosecondsSince(start), control, status);
}

LoopOutcome LoopInstance::Tick(double now_s, neurodmc::ControlAction* control, neurodmc::ControllerStatus* status) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!clocked_) return {};
  const Clock::time_point start = Clock::now();
  const Rejection why = clocked_->Check(now_s);
  const auto& m = clocked_->measurement();
  const std::uint64_t sequence = m ? m->sequence_number : 0;
  const double sample_time = m ? m->sample_time : 0.0;
  if (why == Rejection::kNone && holding_) {
    spdlog::info("loop '{}': fresh inputs again after {} held ticks", settings_.loop_id, held_ticks_);
  }
  holding_ = why != Rejection::kNone;
  if (why != Rejection::kNone) {
    if (why == Rejection::kStale && held_ticks_++ == 0) {  // once per outage, not every tick
      spdlog::warn("loop '{}': tick held the MVs: {}", settings_.loop_id, ToString(why));
    }
    return Publish(node_.Hold(sequence, sample_time, why), MicrosecondsSince(start), control,
                   status);
  }
  held_ticks_ = 0;
  const auto& d = clocked_->disturbance();
  const NodeOutput out =
      node_.StepOn(sequence, sample_time, m->values,
                   d ? Eigen::Ref<const Eigen::VectorXd>(d->values)
                     : Eigen::Ref<const Eigen::VectorXd>(Eigen::VectorXd()));
  return Publish(out, MicrosecondsSince(start), control, status);
}

bool LoopInstance::OnSetPoint(const Eigen::Ref<const Eigen::VectorXd>& values) {
  std::lock_guard<std::mutex> lock(mutex_);
  return node_.OnSetPoint(values);
}

void LoopInstance::OnCommand(const neurodmc::OperatorCommand& command) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (last_command_ && *last_command_ == command.id()) return;  // a repeat of the same command
  last_command_ = command.id();
  const std::string& loop = settings_.loop_id;
  switch (command.command()) {
    case neurodmc::LEARNING_ON: node_.set_learning(true); spdlog::info("loop '{}': learning on", loop); break;
    case neurodmc::LEARNING_OFF: node_.set_learning(false); spdlog::info("loop '{}': learning off", loop); break;
    case neurodmc::AUTO: node_.set_auto(true); spdlog::info("loop '{}': auto", loop); break;
    case neurodmc::MANUAL: node_.set_auto(false); spdlog::info("loop '{}': manual, MVs held", loop); break;
    case neurodmc::RESET_WEIGHTS:
      if (node_.controller().has_learner()) {
        node_.mutable_controller().mutable_learner().mutable_network().InitializeRandom(
            settings_.reset_seed, settings_.reset_scale);
        spdlog::info("loop '{}': weights reset (seed {})", loop, settings_.reset_seed);
      }
      break;
    case neurodmc::SAVE_WEIGHTS: {
      const std::string argument = command.argument().to_string();
      Save(argument.empty() ? settings_.checkpoint : argument, "on request");
      break;
    }
  }
}

void LoopInstance::QueueCheckpoint() {
  std::unique_lock<std::mutex> lock(mutex_);
  since_checkpoint_ = 0;
  if (snapshots_.empty()) return;
  checkpoint_room_.wait(lock, [&] { return queued_snapshots_ < snapshots_.size() || stopping_; });
  if (queued_snapshots_ == snapshots_.size()) return;  // stopping: the exit one follows
  const std::size_t slot = (first_snapshot_ + queued_snapshots_) % snapshots_.size();
  snapshots_[slot] = node_.controller().learner().network();
  snapshot_samples_[slot] = node_.counters().samples;
  ++queued_snapshots_;
  lock.unlock();
  checkpoint_due_.notify_one();
}

bool LoopInstance::SavePendingCheckpoint(std::chrono::milliseconds timeout) {
  std::uint64_t samples = 0;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!checkpoint_due_.wait_for(lock, timeout, [&] { return queued_snapshots_ > 0; })) {
      return false;
    }
    std::swap(snapshots_[first_snapshot_], *saving_);  // moves: no copy, no allocation
    samples = snapshot_samples_[first_snapshot_];
    first_snapshot_ = (first_snapshot_ + 1) % snapshots_.size();
    --queued_snapshots_;
  }
  checkpoint_room_.notify_one();
  try {  // without the lock: the control path goes on meanwhile
    learner::SaveWeights(*saving_, settings_.checkpoint);
    spdlog::info("weights saved to {} at sample {} (periodic)", settings_.checkpoint, samples);
  } catch (const std::exception& e) {
    spdlog::error("cannot save weights: {}", e.what());
  }
  return true;
}

void LoopInstance::SaveAtExit() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  checkpoint_room_.notify_all();
  while (SavePendingCheckpoint(std::chrono::milliseconds(0))) {  // the queued ones are older
  }
  std::lock_guard<std::mutex> lock(mutex_);
  since_checkpoint_ = 0;
  if (!settings_.checkpoint.empty()) Save(settings_.checkpoint, "exit");
  const NodeCounters& counters = node_.counters();
  spdlog::info("loop '{}': stopped after {} samples ({} rejected, {} held by the clock)",
               settings_.loop_id, counters.samples, counters.rejected, counters.late);
}

// Called with mutex_ held.
void LoopInstance::Save(const std::string& path, const char* why) {
  if (path.empty() || !node_.controller().has_learner()) return;
  try {
    learner::SaveWeights(node_.controller().learner().network(), path);
    spdlog::info("weights saved to {} at sample {} ({})", path, node_.counters().samples, why);
  } catch (const std::exception& e) {
    spdlog::error("cannot save weights: {}", e.what());
  }
}

std::uint64_t LoopInstance::handled() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return handled_;
}

}  // namespace neurodmc::controller
