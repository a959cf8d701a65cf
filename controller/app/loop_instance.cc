#include "controller/app/loop_instance.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <utility>

#include "controller/app/controller_checkpoint.h"
#include "learner/learning_watch.h"
#include "learner/weight_file.h"

namespace neurodmc::controller {
namespace {

using Clock = std::chrono::steady_clock;

double MicrosecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

// Keeps the vector's capacity: after the first answer of the largest loop, no allocation.
void Assign(const Eigen::Ref<const Eigen::VectorXd>& values, std::vector<double>* out) {
  out->assign(values.data(), values.data() + values.size());
}

}  // namespace

LoopInstance::LoopInstance(LoopSettings settings, ControllerNode node,
                           std::optional<ClockedInputs> clocked)
    : settings_(std::move(settings)), node_(std::move(node)), drives_(!settings_.standby) {
  if (settings_.standby) {
    spdlog::info("loop '{}': standby, it answers nothing (another controller drives the loop)",
                 settings_.loop_id);
  }
  if (clocked) {
    mailbox_.emplace(std::move(*clocked));
    tick_ = mailbox_->MakeTickInputs();
  }
  // The main thread's copy of the network for periodic checkpoints, of the same shapes.
  if (checkpoints() && settings_.checkpoint_every > 1) {
    saving_.emplace(node_.controller().learner().network());
  }
  floor_ = node_.memory().last_used;  // restored from a checkpoint: go on after it
}

// Called with mutex_ held.
bool LoopInstance::Answer(const NodeOutput& out, double compute_us, LoopReport* report) {
  if (out.rejection != Rejection::kNone && out.rejection != Rejection::kStale &&
      out.rejection != Rejection::kMissing) {
    spdlog::warn("loop '{}': measurement {} rejected: {}{}", settings_.loop_id, out.sequence_number,
                 ToString(out.rejection), out.publish_control ? " (MVs held)" : "");
  }
  ++handled_;
  report->loop_id = settings_.loop_id;
  report->publish_control = out.publish_control;
  report->handled = handled_;
  report->sequence_number = out.sequence_number;
  report->sample_time = out.sample_time;
  const ControlStep& step = *out.step;
  Assign(*out.u, &report->u);  // absolute: operating point + U_c + U_n
  Assign(step.dmc.u_dmc, &report->u_dmc);
  Assign(step.u_network, &report->u_network);
  Assign(step.dmc.delta_u_model, &report->delta_u_model);
  Assign(step.dmc.delta_u_disturbance, &report->delta_u_disturbance);
  Assign(step.dmc.disturbance_estimate, &report->disturbance_estimate);
  Assign(*out.setpoint, &report->setpoint);
  report->accepted = out.rejection == Rejection::kNone;
  report->learning = node_.learning();
  report->auto_mode = node_.automatic();
  report->training_error = out.stepped ? step.training_error : 0.0;
  report->compute_time_us = compute_us;
  report->readback = out.readback != Readback::kUnknown;
  report->learning_paused = node_.controller().learning_paused();
  if (out.stepped && step.rollback) {  // once: the supervisor says it once, then pauses
    // What the watch saw in the window the rollback cut short: often the cause.
    const learner::LearningWatch* watch = node_.controller().watch();
    const std::string seen =
        watch ? watch->DescribeWindowSoFar(settings_.mv_names,
                                           node_.controller().learner().spec().output_scale)
              : std::string();
    spdlog::warn(
        "loop '{}': learning paused at sample {}, weights rolled back to the last good ones: {} "
        "(value {:.6g}, limit {:.6g}); LEARNING_ON resumes{}{}",
        settings_.loop_id, out.sequence_number, learner::ToString(step.verdict.criterion),
        step.verdict.value, step.verdict.limit, seen.empty() ? "" : "; ", seen);
  }
  ReportWatch(out, report);
  report->counters = node_.counters();
  report->checkpoint_due = false;
  if (out.stepped) {
    ++since_checkpoint_;
    report->checkpoint_due =
        settings_.checkpoint_every > 1 && since_checkpoint_ >= settings_.checkpoint_every;
  }
  if (out.rejection == Rejection::kNone) {  // used: stepped, or held in manual
    if (!used_a_sample_ && stale_ > 0) {
      spdlog::info("loop '{}': goes on at sample {}, after {} stale samples", settings_.loop_id,
                   out.sequence_number, stale_);
    }
    used_a_sample_ = true;
    // Before the caller publishes the answer: a restart then never misses an answered
    // sample. 0.3 to 0.75 ms here (formatting 0.13 ms, the rest creating and renaming the
    // file); not fsynced (10 ms more): a kill -9 loses nothing the kernel holds.
    if (settings_.checkpoint_every == 1 && checkpoints()) {
      Save(settings_.checkpoint, nullptr, learner::Durability::kAtomicOnly);
    }
  }
  return true;
}

// Called with mutex_ held.
void LoopInstance::ReportWatch(const NodeOutput& out, LoopReport* report) {
  const NeuralDmc& controller = node_.controller();
  report->learning_warnings = controller.learning_warnings();
  if (!controller.has_learner()) {
    report->network_output_at_bound.clear();
    report->network_output_scale.clear();
    report->network_input_scale.clear();
    return;
  }
  const learner::DisturbanceErrorLearner& learner = controller.learner();
  Assign(learner.spec().output_scale, &report->network_output_scale);
  Assign(learner.bpp().spec().disturbance_scale, &report->network_input_scale);
  const learner::LearningWatch* watch = controller.watch();
  const int nu = learner.num_outputs();
  report->network_output_at_bound.resize(static_cast<std::size_t>(nu));  // kept: no allocation
  for (int j = 0; j < nu; ++j) {
    report->network_output_at_bound[static_cast<std::size_t>(j)] = watch && watch->at_bound()[j];
  }
  if (!out.stepped || watch == nullptr || !out.step->watch_events.any()) return;
  // Once when a warning starts and once when it clears: the watch judges whole windows.
  const learner::WatchEvents& events = out.step->watch_events;
  for (learner::LearningWarning w : learner::kAllLearningWarnings) {
    if ((events.raised & w) != 0) {
      spdlog::warn("loop '{}': WARNING {} at sample {}: {}", settings_.loop_id,
                   learner::ToString(w), out.sequence_number,
                   watch->Describe(w, settings_.mv_names, learner.spec().output_scale));
    }
    if ((events.cleared & w) != 0) {
      spdlog::info("loop '{}': at sample {}, {}", settings_.loop_id, out.sequence_number,
                   watch->DescribeClear(w));
    }
  }
}

// Called with mutex_ held.
bool LoopInstance::Stale(std::uint64_t sequence_number, bool measurement) {
  if (used_a_sample_ || !floor_ || sequence_number >= *floor_) return false;
  int& zero_offers = measurement ? zero_measurements_ : zero_disturbances_;
  if (sequence_number == 0 && ++zero_offers >= 2) {
    spdlog::info(
        "loop '{}': sample 0 offered again: a new run of the plant; the samples up to {} are "
        "forgotten (the network and the DMC's record stay)",
        settings_.loop_id, *floor_);
    node_.EndRun();
    floor_.reset();
    return false;
  }
  if (stale_++ == 0) {
    spdlog::info(
        "loop '{}': sample {} dropped: older than sample {}, where this controller goes on (a "
        "writer's history); such samples are dropped until one is used",
        settings_.loop_id, sequence_number, *floor_);
  }
  return true;
}

void LoopInstance::NoteListening(std::uint64_t sequence_number) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (sequence_number == 0 && floor_ && *floor_ > 0) ++zero_measurements_;
  if (!used_a_sample_ && (!floor_ || sequence_number > *floor_)) floor_ = sequence_number;
}

bool LoopInstance::OnMeasurement(std::uint64_t sequence_number, double sample_time,
                                 const Eigen::Ref<const Eigen::VectorXd>& values,
                                 const Eigen::Ref<const Eigen::VectorXd>& applied_u, double now_s,
                                 LoopReport* report) {
  if (mailbox_) {  // clocked: the tick steps; the loop's lock is not taken
    const Rejection why = mailbox_->PutMeasurement(sequence_number, sample_time, values, now_s);
    if (why != Rejection::kNone) {
      spdlog::warn("loop '{}': measurement {} not kept: {}", settings_.loop_id, sequence_number,
                   ToString(why));
    }
    return false;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (Stale(sequence_number, true)) return false;
  const Clock::time_point start = Clock::now();
  const std::uint64_t runs = node_.new_runs();
  const std::optional<NodeOutput> out =
      node_.OnMeasurement(sequence_number, sample_time, values, applied_u);
  if (node_.new_runs() != runs) {
    spdlog::info(
        "loop '{}': sample 0 offered again after later samples: the plant restarted without "
        "ending its run; a new run (the network and the DMC's record stay)",
        settings_.loop_id);
  }
  return out && Answer(*out, MicrosecondsSince(start), report);
}

bool LoopInstance::OnDisturbance(std::uint64_t sequence_number,
                                 const Eigen::Ref<const Eigen::VectorXd>& values, double now_s,
                                 LoopReport* report) {
  if (mailbox_) {
    const Rejection why = mailbox_->PutDisturbance(sequence_number, values, now_s);
    if (why != Rejection::kNone) {
      spdlog::warn("loop '{}': disturbance {} not kept: {}", settings_.loop_id, sequence_number,
                   ToString(why));
    }
    return false;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (Stale(sequence_number, false)) return false;
  const Clock::time_point start = Clock::now();
  const std::optional<NodeOutput> out = node_.OnDisturbance(sequence_number, values);
  return out && Answer(*out, MicrosecondsSince(start), report);
}

bool LoopInstance::Tick(double now_s, LoopReport* report) {
  if (!mailbox_) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  const Clock::time_point start = Clock::now();
  const Rejection why = mailbox_->Read(now_s, &tick_);
  if (why == Rejection::kNone && holding_) {
    spdlog::info("loop '{}': fresh inputs again after {} held ticks", settings_.loop_id,
                 held_ticks_);
  }
  holding_ = why != Rejection::kNone;
  if (why != Rejection::kNone) {
    if (why == Rejection::kStale && held_ticks_++ == 0) {  // once per outage, not every tick
      spdlog::warn("loop '{}': tick held the MVs: {}", settings_.loop_id, ToString(why));
    }
    return Answer(node_.Hold(tick_.sequence_number, tick_.sample_time, why),
                  MicrosecondsSince(start), report);
  }
  held_ticks_ = 0;
  const NodeOutput out =
      node_.StepOn(tick_.sequence_number, tick_.sample_time, tick_.measurement, tick_.disturbance);
  return Answer(out, MicrosecondsSince(start), report);
}

bool LoopInstance::OnSetPoint(const Eigen::Ref<const Eigen::VectorXd>& values) {
  std::lock_guard<std::mutex> lock(mutex_);
  return node_.OnSetPoint(values);
}

bool LoopInstance::OnOtherController(const std::string& other, std::uint64_t other_samples,
                                     const std::string& own) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool first_time = other_controllers_.insert(other).second;
  if (settings_.standby) {
    if (first_time) {
      spdlog::info("loop '{}': standby beside controller {} ({} samples answered)",
                   settings_.loop_id, other, other_samples);
    }
    return false;
  }
  if (!drives_.load()) return false;
  const bool yields = handled_ < other_samples || (handled_ == other_samples && own > other);
  if (yields) {
    drives_.store(false);
    spdlog::error(
        "loop '{}' is driven by another controller ({}, {} samples answered, this one {}): "
        "this one does not drive it (start it with --standby to run beside it)",
        settings_.loop_id, other, other_samples, handled_);
    return true;
  }
  if (first_time) {
    spdlog::warn(
        "loop '{}': another controller ({}, {} samples answered) answers it too; it "
        "should stand down, this one ({} answered) goes on",
        settings_.loop_id, other, other_samples, handled_);
  }
  return false;
}

bool LoopInstance::NoteArrival(SilenceWatch::Clock::time_point now) {
  const SilenceWatch::Arrival arrival = silence_.Arrived(now);
  if (arrival.silence_ended) {
    spdlog::info("loop '{}': measurements again after {:.1f} s without", settings_.loop_id,
                 std::chrono::duration<double>(*arrival.silence_ended).count());
  }
  return arrival.armed;
}

std::optional<SilenceWatch::Clock::time_point> LoopInstance::CheckSilence(
    SilenceWatch::Clock::time_point now) {
  if (silence_.BecameSilent(now)) {
    ++silences_;
    spdlog::warn(
        "loop '{}': no measurement for {:.1f} s (its sample period is about {:.3g} s): is the "
        "plant silent?",
        settings_.loop_id, std::chrono::duration<double>(silence_.SilentFor(now)).count(),
        std::chrono::duration<double>(silence_.period()).count());
  }
  return silence_.SilentAt();
}

void LoopInstance::OnRunEnded() {
  silence_.Stop();
  std::lock_guard<std::mutex> lock(mutex_);
  node_.EndRun();
  floor_.reset();  // the next run starts at sample 0
  zero_measurements_ = zero_disturbances_ = 0;
}

void LoopInstance::OnCommand(const LoopCommand& command) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (last_command_ && *last_command_ == command.id) return;  // a repeat of the same command
  last_command_ = command.id;
  const std::string& loop = settings_.loop_id;
  switch (command.kind) {
    case LoopCommand::Kind::kLearningOn:
      node_.set_learning(true);
      if (node_.controller().learning_paused()) {
        // After a rollback: the supervisor starts again from the weights now in the network.
        node_.mutable_controller().ResumeSupervisor();
        spdlog::info("loop '{}': learning on, resumed after the supervisor's pause", loop);
      } else {
        spdlog::info("loop '{}': learning on", loop);
      }
      break;
    case LoopCommand::Kind::kLearningOff:
      node_.set_learning(false);
      spdlog::info("loop '{}': learning off", loop);
      break;
    case LoopCommand::Kind::kAuto:
      node_.set_auto(true);
      spdlog::info("loop '{}': auto", loop);
      break;
    case LoopCommand::Kind::kManual:
      node_.set_auto(false);
      spdlog::info("loop '{}': manual, MVs held", loop);
      break;
    case LoopCommand::Kind::kResetWeights:
      if (node_.controller().has_learner()) {
        node_.mutable_controller().mutable_learner().mutable_network().InitializeRandom(
            settings_.reset_seed, settings_.reset_scale);
        node_.mutable_controller().ResumeSupervisor();  // new weights: a fresh start
        spdlog::info("loop '{}': weights reset (seed {})", loop, settings_.reset_seed);
      }
      break;
    case LoopCommand::Kind::kSaveWeights:
      Save(command.argument.empty() ? settings_.checkpoint : command.argument, "on request");
      break;
  }
}

void LoopInstance::PrepareNextSample() {
  std::lock_guard<std::mutex> lock(mutex_);
  node_.PrepareNextStep();
}

void LoopInstance::QueueCheckpoint() {
  std::lock_guard<std::mutex> lock(mutex_);
  since_checkpoint_ = 0;
  if (saving_ && !stopping_) checkpoint_asked_ = true;
}

bool LoopInstance::SavePendingCheckpoint() {
  std::uint64_t samples = 0;
  {
    // The copy: the network into a network of its shapes (no allocation), the memory by
    // value (about 15 small vectors), both of the newest state, so that they belong together.
    std::lock_guard<std::mutex> lock(mutex_);
    if (!checkpoint_asked_) return false;
    checkpoint_asked_ = false;
    *saving_ = node_.controller().learner().network();
    saving_memory_ = node_.memory();
    samples = node_.counters().samples;
  }
  try {  // without the lock: the control path goes on meanwhile
    // Renamed into place without fsync: whole or absent after a kill -9, which loses nothing
    // the kernel holds. With an fsync each, a fast lockstep loop ran 20-35 samples past the
    // checkpoint being written with a period of 10 (idle machine; 10 at most without). The
    // exit checkpoint and SAVE_WEIGHTS are fsynced.
    SaveCheckpoint(settings_.checkpoint, *saving_, saving_memory_, settings_.loop_id,
                   learner::Durability::kAtomicOnly);
    // Debug: a periodic save every N samples is routine, and at info it filled the log.
    spdlog::debug("checkpoint saved to {} at sample {} (periodic)", settings_.checkpoint, samples);
  } catch (const std::exception& e) {
    spdlog::error("cannot save the checkpoint: {}", e.what());
  }
  return true;
}

void LoopInstance::StopCheckpoints() {
  std::lock_guard<std::mutex> lock(mutex_);
  stopping_ = true;
  checkpoint_asked_ = false;  // the exit checkpoint follows, newer
}

void LoopInstance::SaveAtExit() {
  StopCheckpoints();
  std::lock_guard<std::mutex> lock(mutex_);
  since_checkpoint_ = 0;
  if (checkpoints()) Save(settings_.checkpoint, "exit");
  const NodeCounters& counters = node_.counters();
  spdlog::info(
      "loop '{}': stopped after {} samples ({} rejected, {} held by the clock, {} never came)",
      settings_.loop_id, counters.samples, counters.rejected, counters.late,
      node_.skipped_samples());
  // Not in silence: what the learning watch and the supervisor saw over the whole run.
  const NeuralDmc& controller = node_.controller();
  if (counters.rollbacks > 0) {
    spdlog::warn(
        "loop '{}': the learning supervisor rolled the weights back {} time(s) (last: {}){}",
        settings_.loop_id, counters.rollbacks,
        controller.supervisor() ? learner::ToString(controller.supervisor()->last_reason())
                                : "unknown",
        controller.learning_paused() ? "; learning is paused" : "");
  }
  const learner::LearningWatch* watch = controller.watch();
  if (watch == nullptr) return;
  bool any = false;
  for (learner::LearningWarning w : learner::kAllLearningWarnings) {
    const std::uint64_t samples = watch->active_samples(w);
    if (samples == 0) continue;
    any = true;
    std::string mvs;
    if (w == learner::kOutputAtBound) {
      for (int j = 0; j < watch->num_mvs(); ++j) {
        if (!watch->ever_at_bound()[j]) continue;
        const auto index = static_cast<std::size_t>(j);
        mvs +=
            (mvs.empty() ? " (MVs " : ", ") +
            (index < settings_.mv_names.size() ? settings_.mv_names[index] : std::to_string(j + 1));
      }
      if (!mvs.empty()) mvs += ")";
    }
    spdlog::warn("loop '{}': WARNING {} was in force for {} of {} samples{}{}", settings_.loop_id,
                 learner::ToString(w), samples, counters.samples, mvs,
                 watch->active(w) ? ", and still is" : "");
  }
  if (!any) spdlog::info("loop '{}': no learning warnings", settings_.loop_id);
}

// Called with mutex_ held.
void LoopInstance::Save(const std::string& path, const char* why, learner::Durability durability) {
  if (path.empty() || !node_.controller().has_learner()) return;
  try {
    SaveCheckpoint(path, node_.controller().learner().network(), node_.memory(), settings_.loop_id,
                   durability);
    if (why != nullptr) {
      spdlog::info("checkpoint saved to {} at sample {} ({})", path, node_.counters().samples, why);
    }
  } catch (const std::exception& e) {
    spdlog::error("cannot save the checkpoint: {}", e.what());
  }
}

std::uint64_t LoopInstance::handled() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return handled_;
}

std::optional<learner::Mlp> LoopInstance::CopyNetwork() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!node_.controller().has_learner()) return std::nullopt;
  return node_.controller().learner().network();
}

}  // namespace neurodmc::controller
