#include "controller/app/loop_instance.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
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
    : settings_(std::move(settings)),
      node_(std::move(node)),
      drives_(!settings_.standby),
      follows_(settings_.standby),
      reported_cv_states_(static_cast<std::size_t>(node_.controller().dmc().num_outputs()),
                          CvState::kGood),
      watch_(settings_.takeover_timeout) {
  if (settings_.standby) {
    if (clocked) {
      throw std::invalid_argument(
          "loop '" + settings_.loop_id +
          "': a hot standby (--standby) needs triggered mode: on its own clock it would step "
          "other samples than the primary");
    }
    spdlog::info(
        "loop '{}': hot standby: it steps every sample as the controller that drives the loop "
        "does, publishes nothing, and takes over when an answer has not come within {:.3g} ms",
        settings_.loop_id,
        std::chrono::duration<double, std::milli>(settings_.takeover_timeout).count());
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
  ReportCvStates(out, report);
  report->counters = node_.counters();
  report->checkpoint_due = false;
  report->drive_term = term_;
  report->took_over_at = took_over_at_;
  report->follows = follows_.load();
  report->awaits_driver = false;
  if (report->follows) Follow(report);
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
void LoopInstance::ReportCvStates(const NodeOutput& out, LoopReport* report) {
  const CvHealth& health = node_.cv_health();
  const std::size_t ny = reported_cv_states_.size();
  report->cv_state.resize(ny);  // kept: no allocation
  report->bad_reads = health.bad_reads();
  for (std::size_t i = 0; i < ny; ++i) {
    const CvState state = health.enabled() ? health.state(static_cast<int>(i)) : CvState::kGood;
    report->cv_state[i] = static_cast<std::uint8_t>(state);
    if (state == reported_cv_states_[i]) continue;
    static constexpr const char* kMeaning[] = {
        "its readings are used again", "its reading is bad: predicted from the model",
        "bad past its budget: dropped from the DMC, which controls the other CVs",
        "a critical CV bad past its budget: the controller holds the MVs"};
    const std::string name =
        i < settings_.cv_names.size() ? settings_.cv_names[i] : "CV " + std::to_string(i + 1);
    const auto log_level = state == CvState::kGood ? spdlog::level::info : spdlog::level::warn;
    spdlog::log(log_level, "loop '{}': {} {} → {} at sample {}: {}", settings_.loop_id, name,
                ToString(reported_cv_states_[i]), ToString(state), out.sequence_number,
                kMeaning[static_cast<int>(state)]);
    reported_cv_states_[i] = state;
  }
}

// Called with mutex_ held.
void LoopInstance::Follow(LoopReport* report) {
  if (report->accepted) {  // a step (not a re-offer answered again, nor a rejection)
    // The step in a row, for the comparison with the driver's (capacity kept: no allocation).
    own_values_.clear();
    own_values_.insert(own_values_.end(), report->delta_u_model.begin(),
                       report->delta_u_model.end());
    own_values_.insert(own_values_.end(), report->delta_u_disturbance.begin(),
                       report->delta_u_disturbance.end());
    own_values_.insert(own_values_.end(), report->disturbance_estimate.begin(),
                       report->disturbance_estimate.end());
    own_step_ = report->sequence_number;
    CompareSteps();
  }
  if (!report->publish_control) return;  // a status alone: the driver sends no control either
  if (watch_.Await(report->sequence_number, Clock::now())) {
    pending_ = *report;
    report->awaits_driver = true;
  }
}

// Called with mutex_ held.
void LoopInstance::CompareSteps() {
  if (!own_step_ || !driver_step_ || *own_step_ != *driver_step_) return;
  const std::uint64_t sample = *own_step_;
  own_step_.reset();  // once per sample
  if (own_values_.size() != driver_values_.size()) {
    follow_error_ = std::numeric_limits<double>::infinity();
  } else {
    for (std::size_t i = 0; i < own_values_.size(); ++i) {
      const double difference = std::abs(own_values_[i] - driver_values_[i]);
      follow_error_ =
          std::max(follow_error_,
                   std::isnan(difference) ? std::numeric_limits<double>::infinity() : difference);
    }
  }
  ++steps_compared_;
  // Round-off of the wire's absolute values is far below this (kWireRoundOff in the tests).
  if (!out_of_step_ && follow_error_ > 1e-9) {
    out_of_step_ = true;
    spdlog::warn(
        "loop '{}': this standby is out of step with the controller that drives (its step at "
        "sample {} differs by {:.3g} in ΔU_m, ΔU_d or d̂): a takeover would not be bumpless. "
        "Start the standby with the primary, before the plant's first sample",
        settings_.loop_id, sample, follow_error_);
  }
}

bool LoopInstance::TakeOverIfOverdue(std::chrono::steady_clock::time_point now,
                                     LoopReport* report) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!follows_.load() || !watch_.Overdue(now)) return false;
  watch_.Clear();
  term_ = driver_term_ + 1;
  took_over_at_ = pending_.sequence_number;
  *report = pending_;
  report->follows = false;
  report->awaits_driver = false;
  report->checkpoint_due = false;  // asked for when it was computed
  report->drive_term = term_;
  report->took_over_at = took_over_at_;
  drives_.store(true);
  follows_.store(false);
  spdlog::warn(
      "loop '{}': took over from controller {} at sample {}: its answer did not come within "
      "{:.3g} ms (drive term {}; {} steps compared, largest difference {:.3g})",
      settings_.loop_id, driver_.empty() ? "?" : driver_, took_over_at_,
      std::chrono::duration<double, std::milli>(settings_.takeover_timeout).count(), term_,
      steps_compared_, follow_error_);
  return true;
}

std::optional<std::chrono::steady_clock::time_point> LoopInstance::takeover_deadline() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return follows_.load() ? watch_.deadline() : std::nullopt;
}

std::uint32_t LoopInstance::drive_term() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return term_;
}

double LoopInstance::follow_error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return follow_error_;
}

std::uint64_t LoopInstance::steps_compared() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return steps_compared_;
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
    watch_.NewRun();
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

bool LoopInstance::OnOtherController(const OtherControllerStatus& status, const std::string& own) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string& other = status.writer;
  const std::uint64_t other_samples = status.samples;
  const bool first_time = other_controllers_.insert(other).second;
  if (follows_.load()) {
    if (status.drive_term < driver_term_) return false;  // an old driver that stood down
    driver_term_ = status.drive_term;
    if (driver_ != other) {
      spdlog::info("loop '{}': standby beside controller {} ({} samples answered, drive term {})",
                   settings_.loop_id, other, other_samples, status.drive_term);
      driver_ = other;
    }
    watch_.PrimaryAnswered(status.sequence_number);
    if (status.accepted) {
      driver_values_.clear();
      driver_values_.insert(driver_values_.end(), status.delta_u_model.begin(),
                            status.delta_u_model.end());
      driver_values_.insert(driver_values_.end(), status.delta_u_disturbance.begin(),
                            status.delta_u_disturbance.end());
      driver_values_.insert(driver_values_.end(), status.disturbance_estimate.begin(),
                            status.disturbance_estimate.end());
      driver_step_ = status.sequence_number;
      CompareSteps();
    }
    return false;
  }
  if (!drives_.load()) return false;
  if (status.drive_term > term_) {
    // A standby took over (this one stalled, or its answers came late): it drives now, and
    // this one follows it, stepping the same inputs, ready to take over in its turn.
    drives_.store(false);
    follows_.store(true);
    driver_term_ = status.drive_term;
    driver_ = other;
    watch_.Clear();
    spdlog::warn(
        "loop '{}': controller {} took over the loop (drive term {}, this one {}): this one "
        "stands down and follows it as a hot standby",
        settings_.loop_id, other, status.drive_term, term_);
    return false;
  }
  if (status.drive_term < term_) {
    if (first_time) {
      spdlog::info(
          "loop '{}': controller {} (drive term {}) still answers; this one took over at term "
          "{} and goes on: it stands down when it hears this one",
          settings_.loop_id, other, status.drive_term, term_);
    }
    return false;
  }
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
  watch_.NewRun();
  own_step_.reset();
  driver_step_.reset();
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
  if (steps_compared_ > 0 || term_ > 0) {
    spdlog::info(
        "loop '{}': {} at exit (drive term {}{}); {} of the driver's steps compared with its own "
        "as a standby, largest difference {:.3g}",
        settings_.loop_id, follows_.load() ? "a standby" : "driving", term_,
        term_ > 0 ? fmt::format(", took over at sample {}", took_over_at_) : std::string(),
        steps_compared_, follow_error_);
  }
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
