#include "plant/app/plant_runner.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <utility>

#include "common/duration.h"
#include "tools/process/process_support.h"

namespace neurodmc::plant {

namespace {

// How often a wait looks at the stop request.
constexpr std::chrono::milliseconds kStopPoll{100};

bool SameValues(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && (a.array() == b.array()).all();
}

}  // namespace

int ExitCodeOf(PlantRunStatus status) {
  switch (status) {
    case PlantRunStatus::kRunning:
    case PlantRunStatus::kDone:
    case PlantRunStatus::kStopped:
      return process::kExitOk;
    case PlantRunStatus::kTimeout:
      return process::kExitTimeout;
    case PlantRunStatus::kWriteFailed:
    case PlantRunStatus::kPlantFailed:
      break;
  }
  return process::kExitFailure;
}

PlantRunner::PlantRunner(SampleSource& source, PlantPorts& ports, RunClock& clock,
                         PlantRunnerOptions options)
    : source_(source),
      ports_(ports),
      clock_(clock),
      options_(std::move(options)),
      shape_(source.shape()),
      cost_(shape_.num_outputs, shape_.num_inputs, shape_.sample_time),
      no_move_(Eigen::VectorXd::Zero(shape_.num_inputs)),
      held_(Eigen::VectorXd::Zero(shape_.num_inputs)) {}

const PlantRunResult& PlantRunner::Run() {
  while (Step() == PlantRunStatus::kRunning) {
  }
  return result_;
}

PlantRunStatus PlantRunner::Step() {
  if (result_.status != PlantRunStatus::kRunning) return result_.status;
  if (next_ >= shape_.samples) return Finish(PlantRunStatus::kDone);
  if (clock_.StopRequested()) return Finish(PlantRunStatus::kStopped);
  const long k = next_;
  if (k == 0) ports_.TakeHeldControl(0, &result_.u);  // the MVs in force before the run
  source_.Fill(k, &sample_);
  if (!options_.readback) {
    sample_.applied_u.resize(0);
  } else if (!source_.FillsAppliedU()) {
    sample_.applied_u = result_.u;  // what was applied from sample k−1 to k
  }

  if (sample_.setpoint.size() > 0 && !SameValues(sample_.setpoint, published_setpoint_)) {
    if (!ports_.PublishSetPoint(sample_)) {
      spdlog::error("set point write failed at sample {}", k);
      return Finish(PlantRunStatus::kWriteFailed);
    }
    // In lockstep the controller must hold the new set point before this sample reaches it.
    if (options_.lockstep && !ports_.WaitSetPointAcknowledged(options_.timeout)) {
      spdlog::warn("set point at sample {} not acknowledged", k);
    }
    published_setpoint_ = sample_.setpoint;
  }
  const RunTime offered = clock_.Now();
  if (!ports_.PublishSample(sample_)) {
    spdlog::error("write failed at sample {}", k);
    return Finish(PlantRunStatus::kWriteFailed);
  }
  ++result_.published;

  if (options_.lockstep || k == 0) {
    const PlantRunStatus handshake = Handshake();
    if (handshake != PlantRunStatus::kRunning) return Finish(handshake);
    if (k == 0) start_ = clock_.Now();
  }
  if (!options_.lockstep) {
    RunTime tick = start_ + FromSeconds(source_.TickSeconds(k));
    if (k > 0) {
      // The controller has at least half a period from the measurement to the tick. A
      // simulator that published later than that (its own process stalled: a busy machine)
      // slips its schedule instead: otherwise one stall makes every sample behind it count a
      // control as late that was never waited for (the clusters of late controls under load).
      const double period = source_.TickSeconds(k) - source_.TickSeconds(k - 1);
      const RunTime due = offered + FromSeconds(0.5 * period);
      if (tick < due) {
        start_ += due - tick;
        tick = due;
        ++result_.slips;
      }
    }
    AwaitAnswer(tick);
    clock_.SleepUntil(tick);
    if (clock_.StopRequested()) return Finish(PlantRunStatus::kStopped);
  }
  in_force_ = result_.u;
  // A control that comes after its sample's tick is stale: applied at a later tick, it
  // would be a move at a sample the controller's record does not have it at, and when no
  // readback of that tick reaches the controller (its samples lost), nothing corrects the
  // record. So a tick applies the control answering its sample (or, between the
  // controller's samples, the last one that came in time), or holds the MVs in force.
  const std::uint64_t fresh_from = stale_through_ ? *stale_through_ + 1 : 0;
  const bool answered =
      ports_.TakeHeldControl(sample_.control_due ? sample_.sequence_number : fresh_from, &held_);
  if (answered) {
    result_.u = held_;
  } else if (sample_.control_due) {
    if (!options_.lockstep) ++result_.late;
    stale_through_ = sample_.sequence_number;
  }
  if (options_.faults != nullptr) options_.faults->Apply(in_force_, &result_.u);
  AddToCost();

  const AdvanceStatus status = source_.Apply(k, result_.u);
  if (status != AdvanceStatus::kOk) {
    spdlog::error("the plant could not advance at sample {} (status {})", k,
                  static_cast<int>(status));
    return Finish(PlantRunStatus::kPlantFailed);
  }
  ++result_.applied;
  ++next_;
  if (options_.log_progress && next_ % std::max(1L, shape_.samples / 10) == 0) {
    spdlog::info("sample {}/{} ({} late)", next_, shape_.samples, result_.late);
  }
  return next_ >= shape_.samples ? Finish(PlantRunStatus::kDone) : PlantRunStatus::kRunning;
}

PlantRunStatus PlantRunner::Handshake() {
  const RunTime give_up = clock_.Now() + options_.timeout;
  bool answered = AwaitAnswer(std::min(give_up, clock_.Now() + options_.reoffer_every));
  while (!answered && clock_.Now() < give_up && !clock_.StopRequested()) {
    spdlog::debug("sample {} not answered yet: publishing it again", sample_.sequence_number);
    if (!ports_.PublishSample(sample_)) {
      spdlog::error("write failed at sample {}", sample_.sequence_number);
      return PlantRunStatus::kWriteFailed;
    }
    ++result_.reoffers;
    answered = AwaitAnswer(std::min(give_up, clock_.Now() + options_.reoffer_every));
  }
  if (answered) return PlantRunStatus::kRunning;
  if (clock_.StopRequested()) return PlantRunStatus::kStopped;
  spdlog::error("no control answered sample {} within {} s{}", sample_.sequence_number,
                std::chrono::duration<double>(options_.timeout).count(), options_.timeout_hint);
  return PlantRunStatus::kTimeout;
}

bool PlantRunner::AwaitAnswer(RunTime deadline) {
  for (;;) {
    if (ports_.WaitForAnswer(sample_, std::min(deadline, clock_.Now() + kStopPoll))) return true;
    if (clock_.Now() >= deadline || clock_.StopRequested()) return false;
  }
}

void PlantRunner::AddToCost() {
  if (shape_.cycle_length <= 0 || sample_.output_deviation.size() == 0) return;
  cost_.Add(sample_.output_deviation, sample_.setpoint_deviation, no_move_);
  if (cost_.samples() < shape_.cycle_length) return;
  const Eigen::VectorXd ise = cost_.Stats().ise;
  result_.ise_per_cycle.push_back(ise);
  if (options_.log_progress) {
    spdlog::info("cycle {}: ISE {:.6g} (per CV: {}; {} late so far)", result_.ise_per_cycle.size(),
                 ise.sum(), fmt::join(ise.data(), ise.data() + ise.size(), ", "), result_.late);
  }
  cost_.Reset();
}

PlantRunStatus PlantRunner::Finish(PlantRunStatus status) {
  result_.status = status;
  // However it ended, the run is over: the readers are told so, after its last sample.
  if (result_.published > 0 && !ports_.AnnounceEnd()) {
    spdlog::warn("the end of the run could not be announced");
  }
  return status;
}

}  // namespace neurodmc::plant
