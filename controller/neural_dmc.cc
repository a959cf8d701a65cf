#include "controller/neural_dmc.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace neurodmc::controller {

NeuralDmc::NeuralDmc(Dmc dmc, std::optional<learner::DisturbanceErrorLearner> learner,
                     learner::SupervisorSettings supervisor, learner::WatchSettings watch)
    : dmc_(std::move(dmc)), learner_(std::move(learner)) {
  u_network_before_ = Eigen::VectorXd::Zero(dmc_.num_inputs());
  pinned_before_ = Eigen::VectorXd::Zero(dmc_.num_inputs());
  target_ = Eigen::VectorXd::Zero(dmc_.num_inputs());
  if (!learner_) return;
  if (learner_->num_outputs() != dmc_.num_inputs()) {
    throw std::invalid_argument("NeuralDmc: the network has " +
                                std::to_string(learner_->num_outputs()) + " outputs but the DMC " +
                                std::to_string(dmc_.num_inputs()) + " MVs");
  }
  if (learner_->bpp().num_disturbances() != dmc_.num_disturbances()) {
    throw std::invalid_argument(
        "NeuralDmc: the BPP takes " + std::to_string(learner_->bpp().num_disturbances()) +
        " disturbances but the model has " + std::to_string(dmc_.num_disturbances()));
  }
  if (watch.enabled) {
    watch_.emplace(dmc_.num_inputs(), dmc_.num_outputs(),
                   learner::ResolveWatchSettings(std::move(watch), supervisor));
  }
  if (supervisor.enabled) {
    supervisor_.emplace(learner_->network(), dmc_.num_outputs(), std::move(supervisor));
  }
  network_output_ = Eigen::VectorXd::Zero(dmc_.num_inputs());
  training_error_ = Eigen::VectorXd::Zero(dmc_.num_inputs());
  tracking_error_ = Eigen::VectorXd::Zero(dmc_.num_outputs());
  filtered_error_ = Eigen::VectorXd::Zero(learner_->spec().tracking_weight.size() +
                                          learner_->spec().estimate_weight.size());
}

void NeuralDmc::ResumeSupervisor() {
  if (supervisor_) supervisor_->Resume(learner_->network());
  if (watch_) watch_->Restart();
}

void NeuralDmc::Watch(const Eigen::Ref<const Eigen::VectorXd>& y,
                      const Eigen::Ref<const Eigen::VectorXd>& r, ControlStep* step) {
  step->watch_events = {};
  if (!watch_) return;
  // Into preallocated vectors, as for the supervisor.
  network_output_ = step->u_network.cwiseQuotient(learner_->spec().output_scale);
  training_error_ = target_.cwiseQuotient(learner_->spec().output_scale);
  tracking_error_ = r - y;
  step->watch_events =
      watch_->Observe({network_output_, training_error_, tracking_error_, step->learning});
  step->warnings = watch_->warnings();
  step->at_bound = watch_->at_bound();  // same size: no allocation
}

void NeuralDmc::Supervise(const Eigen::Ref<const Eigen::VectorXd>& y,
                          const Eigen::Ref<const Eigen::VectorXd>& r, ControlStep* step) {
  step->rollback = false;
  step->verdict = {};
  if (!supervisor_) return;
  // Into preallocated vectors: a Ref of an expression would evaluate into a temporary.
  // What was learned from (ΔU_d without the MVs the limits pinned), in network units.
  training_error_ = target_.cwiseQuotient(learner_->spec().output_scale);
  tracking_error_ = r - y;
  step->verdict =
      supervisor_->Observe({training_error_, tracking_error_, step->learning}, learner_->network());
  if (!step->verdict.rollback) return;
  // U_n(k) came from the weights that tripped: make it again with the last good ones.
  supervisor_->RestoreLastGood(&learner_->mutable_network());
  learner_->RecomputeOutput(step->u_network);
  step->rollback = true;
}

ControlStep NeuralDmc::MakeControlStep() const {
  ControlStep step;
  step.u = Eigen::VectorXd::Zero(dmc_.num_inputs());
  step.u_network = Eigen::VectorXd::Zero(dmc_.num_inputs());
  step.dmc = dmc_.MakeMoves();
  step.at_bound = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(dmc_.num_inputs(), false);
  return step;
}

void NeuralDmc::Reset() {
  dmc_.Reset();
  if (learner_) learner_->Reset();
  if (watch_) watch_->Restart();
}

DmcStatus NeuralDmc::Step(const Eigen::Ref<const Eigen::VectorXd>& y,
                          const Eigen::Ref<const Eigen::VectorXd>& d,
                          const Eigen::Ref<const Eigen::VectorXd>& r, bool learn,
                          ControlStep* step) {
  if (step->u.size() != dmc_.num_inputs() || step->u_network.size() != dmc_.num_inputs()) {
    return DmcStatus::kBadInputSize;
  }
  // U_n(k−1), and the MVs the limits pinned at k−1: the constrained move bounds U_c + U_n.
  u_network_before_ = step->u_network;
  pinned_before_ = step->dmc.pinned;
  const DmcStatus status = dmc_.Plan(y, d, r, &step->dmc);
  if (status != DmcStatus::kOk) return status;
  if (learner_) {
    // Learn from ΔU_d(k) against the pass that produced U_n(k−1), then make U_n(k). An MV
    // whose move a limit pinned at k−1 is not learned for (controller/LIMITS.md): the DMC
    // could not answer there, so its ΔU_d says nothing about U_n(k−1).
    target_ = step->dmc.delta_u_disturbance.cwiseProduct((1.0 - pinned_before_.array()).matrix());
    // The filtered update's error (learner/LEARNING.md): the weighted tracking error, then
    // the weighted unmodelled effect d̂, as the learner's spec composes it.
    const learner::LearnerSpec& spec = learner_->spec();
    const Eigen::Index nt = spec.tracking_weight.size(), ne = spec.estimate_weight.size();
    if (nt > 0) filtered_error_.head(nt) = spec.tracking_weight.cwiseProduct(y - r);
    if (ne > 0) {
      filtered_error_.tail(ne) = spec.estimate_weight.cwiseProduct(step->dmc.disturbance_estimate);
    }
    // Readings so far out (finite, but past any valid range a plant file sets) that the
    // error's square overflows: a step on it would publish an infinite training error and
    // drive the weights to infinities. Found by tests/fuzz; the DMC's move is the node's
    // to guard.
    const bool learning = learn && !learning_paused() &&
                          std::isfinite(target_.cwiseQuotient(spec.output_scale).squaredNorm()) &&
                          std::isfinite(filtered_error_.squaredNorm());
    step->training_error = learner_->Step(d, target_, learning, step->u_network, filtered_error_);
    step->learning = learning;
    Supervise(y, r, step);
    Watch(y, r, step);
  }
  dmc_.Commit(step->u_network, u_network_before_, &step->dmc);
  step->u = step->dmc.u_dmc + step->u_network;
  return DmcStatus::kOk;
}

}  // namespace neurodmc::controller
