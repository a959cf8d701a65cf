#include "learner/disturbance_error_learner.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "learner/demand.h"

namespace neurodmc::learner {

DisturbanceErrorLearner::DisturbanceErrorLearner(Mlp network, Bpp bpp, LearnerSpec spec)
    : network_(std::move(network)), bpp_(std::move(bpp)), spec_(std::move(spec)) {
  if (bpp_.input_size() != network_.num_inputs()) {
    throw std::invalid_argument(
        "DisturbanceErrorLearner: the BPP gives " + std::to_string(bpp_.input_size()) +
        " inputs (" + std::to_string(bpp_.num_disturbances()) + " disturbances x " +
        std::to_string(bpp_.spec().delays.size()) + " delays) but the network takes " +
        std::to_string(network_.num_inputs()));
  }
  if (spec_.output_scale.size() != network_.num_outputs()) {
    throw std::invalid_argument(
        "DisturbanceErrorLearner: output_scale has " + std::to_string(spec_.output_scale.size()) +
        " entries but the network has " + std::to_string(network_.num_outputs()) + " outputs");
  }
  for (Eigen::Index j = 0; j < spec_.output_scale.size(); ++j) {
    if (!(spec_.output_scale[j] > 0.0) || !std::isfinite(spec_.output_scale[j])) {
      throw std::invalid_argument("DisturbanceErrorLearner: output_scale[" + std::to_string(j) +
                                  "] must be finite and > 0, got " +
                                  std::to_string(spec_.output_scale[j]));
    }
  }
  if (!(spec_.learning_rate >= 0.0) || !std::isfinite(spec_.learning_rate)) {
    throw std::invalid_argument(
        "DisturbanceErrorLearner: learning_rate must be finite and >= 0, got " +
        std::to_string(spec_.learning_rate));
  }
  passes_[0] = network_.MakeForwardPass();
  passes_[1] = network_.MakeForwardPass();
  workspace_ = network_.MakeWorkspace();
  output_error_ = Eigen::VectorXd::Zero(network_.num_outputs());
}

double DisturbanceErrorLearner::Step(const Eigen::Ref<const Eigen::VectorXd>& disturbance,
                                     const Eigen::Ref<const Eigen::VectorXd>& delta_u_disturbance,
                                     bool learn, Eigen::Ref<Eigen::VectorXd> u_network) {
  Demand(delta_u_disturbance.size() == network_.num_outputs(),
         "delta_u_disturbance.size() == num_outputs()");
  Demand(u_network.size() == network_.num_outputs(), "u_network.size() == num_outputs()");
  double squared_error = 0.0;
  if (learn && has_previous_) {
    // Eqs. 12-13: T(k) − U_n(k−1) = ΔU_d(k), in network units.
    output_error_ = delta_u_disturbance.cwiseQuotient(spec_.output_scale);
    squared_error = output_error_.squaredNorm();
    // Through the pass that produced U_n(k−1): its inputs and activations, not D(k)'s.
    network_.Backpropagate(passes_[previous_], output_error_, spec_.learning_rate, &workspace_);
  }
  bpp_.Push(disturbance);
  const int current = 1 - previous_;
  network_.Forward(bpp_.input(), &passes_[current]);
  u_network = spec_.output_scale.cwiseProduct(passes_[current].layer_outputs.back());
  previous_ = current;
  has_previous_ = true;
  return squared_error;
}

void DisturbanceErrorLearner::RecomputeOutput(Eigen::Ref<Eigen::VectorXd> u_network) {
  Demand(has_previous_, "RecomputeOutput() after a Step()");
  Demand(u_network.size() == network_.num_outputs(), "u_network.size() == num_outputs()");
  network_.Forward(bpp_.input(), &passes_[previous_]);
  u_network = spec_.output_scale.cwiseProduct(passes_[previous_].layer_outputs.back());
}

LearnerMemory DisturbanceErrorLearner::memory() const {
  return {bpp_.memory(), has_previous_, passes_[previous_].layer_outputs};
}

void DisturbanceErrorLearner::Restore(const LearnerMemory& memory) {
  const std::vector<Eigen::VectorXd>& layers = passes_[0].layer_outputs;
  bool fits = memory.previous_pass.size() == layers.size();
  for (std::size_t l = 0; fits && l < layers.size(); ++l) {
    fits =
        memory.previous_pass[l].size() == layers[l].size() && memory.previous_pass[l].allFinite();
  }
  if (!fits) {
    throw std::invalid_argument(
        "DisturbanceErrorLearner: the forward pass to restore does not fit the network");
  }
  bpp_.Restore(memory.bpp);
  previous_ = 0;
  passes_[0].layer_outputs = memory.previous_pass;
  has_previous_ = memory.has_previous;
}

void DisturbanceErrorLearner::Reset() {
  bpp_.Reset();
  has_previous_ = false;
  previous_ = 0;
}

}  // namespace neurodmc::learner
