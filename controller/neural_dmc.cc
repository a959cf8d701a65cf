#include "controller/neural_dmc.h"

#include <stdexcept>
#include <string>

namespace neurodmc::controller {

NeuralDmc::NeuralDmc(Dmc dmc, std::optional<learner::DisturbanceErrorLearner> learner)
    : dmc_(std::move(dmc)), learner_(std::move(learner)) {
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
}

ControlStep NeuralDmc::MakeControlStep() const {
  ControlStep step;
  step.u = Eigen::VectorXd::Zero(dmc_.num_inputs());
  step.u_network = Eigen::VectorXd::Zero(dmc_.num_inputs());
  step.dmc = dmc_.MakeMoves();
  return step;
}

void NeuralDmc::Reset() {
  dmc_.Reset();
  if (learner_) learner_->Reset();
}

DmcStatus NeuralDmc::Step(const Eigen::Ref<const Eigen::VectorXd>& y,
                          const Eigen::Ref<const Eigen::VectorXd>& d,
                          const Eigen::Ref<const Eigen::VectorXd>& r, bool learn,
                          ControlStep* step) {
  if (step->u.size() != dmc_.num_inputs() || step->u_network.size() != dmc_.num_inputs()) {
    return DmcStatus::kBadInputSize;
  }
  const DmcStatus status = dmc_.Step(y, d, r, &step->dmc);
  if (status != DmcStatus::kOk) return status;
  if (learner_) {
    // Learn from ΔU_d(k) against the pass that produced U_n(k−1), then make U_n(k).
    step->training_error = learner_->Step(d, step->dmc.delta_u_disturbance, learn, step->u_network);
    step->learning = learn;
  }
  step->u = step->dmc.u_dmc + step->u_network;
  return DmcStatus::kOk;
}

}  // namespace neurodmc::controller
