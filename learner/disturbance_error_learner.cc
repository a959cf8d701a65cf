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
  if (spec_.update == LearnerUpdate::kFiltered) {
    const int m = static_cast<int>(spec_.network_effect.size());
    if (m < 1) {
      throw std::invalid_argument(
          "DisturbanceErrorLearner: the filtered update needs the "
          "network's effect on its error (at least one sample)");
    }
    if (bpp_.spec().lookback < m - 1) {
      throw std::invalid_argument(
          "DisturbanceErrorLearner: the BPP looks back " + std::to_string(bpp_.spec().lookback) +
          " samples but the filtered update needs " + std::to_string(m - 1));
    }
    const int nu = network_.num_outputs();
    error_size_ = static_cast<int>(spec_.network_effect.front().rows());
    effect_norm_ = Eigen::VectorXd::Zero(m);
    for (int j = 0; j < m; ++j) {
      const Eigen::MatrixXd& a = spec_.network_effect[static_cast<std::size_t>(j)];
      if (a.rows() != error_size_ || error_size_ < 1 || a.cols() != nu || !a.allFinite()) {
        throw std::invalid_argument("DisturbanceErrorLearner: network_effect[" + std::to_string(j) +
                                    "] must be finite and " + std::to_string(error_size_) + " x " +
                                    std::to_string(nu));
      }
      effect_norm_[j] = a.norm();
    }
    const Eigen::Index weighted = spec_.tracking_weight.size() + spec_.estimate_weight.size();
    if (weighted > 0 && weighted != error_size_) {
      throw std::invalid_argument("DisturbanceErrorLearner: the error's weights make " +
                                  std::to_string(weighted) + " rows but the effect has " +
                                  std::to_string(error_size_));
    }
    if (!(effect_norm_.sum() > 0.0)) {
      throw std::invalid_argument("DisturbanceErrorLearner: the network's effect is zero");
    }
    if (!(spec_.regularization > 0.0) || !std::isfinite(spec_.regularization)) {
      throw std::invalid_argument("DisturbanceErrorLearner: regularization must be > 0");
    }
    jacobian_.emplace(network_, m, error_size_);
    const int nw = network_.num_weights();
    filtered_jacobian_.setZero(error_size_, nw);
    gram_ = Eigen::MatrixXd::Zero(error_size_, error_size_);
    gram_solver_ = Eigen::LDLT<Eigen::MatrixXd>(error_size_);
    projected_error_ = Eigen::VectorXd::Zero(error_size_);
    weight_step_ = Eigen::VectorXd::Zero(nw);
    const double total = effect_norm_.sum();
    regularization_floor_ = spec_.regularization * total * total;
  }
  passes_[0] = network_.MakeForwardPass();
  passes_[1] = network_.MakeForwardPass();
  workspace_ = network_.MakeWorkspace();
  output_error_ = Eigen::VectorXd::Zero(network_.num_outputs());
}

void DisturbanceErrorLearner::ComputeFilteredJacobian() {
  // e(k) holds the network's own past outputs: e(k) = (the disturbance's part) +
  // Σ_j A_j O(k−j), so ∂e/∂W = Φ = Σ_j A_j ∂O(k−j)/∂W. Each pass is made again from its
  // sample's input with today's weights, the usual approximation of filtered-error learning
  // while the weights change slowly.
  Eigen::MatrixXd& past_inputs = jacobian_->past_inputs();
  for (Eigen::Index j = 1; j <= past_inputs.cols(); ++j) {
    // The BPP has not taken D(k) yet, so its input j − 1 samples ago made U_n(k−j).
    bpp_.PastInput(static_cast<int>(j - 1), past_inputs.col(j - 1));
  }
  jacobian_->Compute(network_, spec_.network_effect, &filtered_jacobian_);
  gram_.noalias() = filtered_jacobian_ * filtered_jacobian_.transpose();
  gram_.diagonal().array() += regularization_floor_;
  gram_solver_.compute(gram_);
}

void DisturbanceErrorLearner::PrepareNextStep() {
  if (spec_.update != LearnerUpdate::kFiltered || !has_previous_ || prepared_) return;
  ComputeFilteredJacobian();
  prepared_ = true;
}

void DisturbanceErrorLearner::LearnFiltered(const Eigen::Ref<const Eigen::VectorXd>& error) {
  Demand(error.size() == error_size_, "filtered_error has one entry per row of the A_j");
  if (!prepared_) ComputeFilteredJacobian();
  // The regularised Gauss-Newton (affine projection) step ΔW = −η Φᵀ (ΦΦᵀ + λI)⁻¹ e: to
  // first order it removes the fraction η of e in every direction of e at once, whatever
  // the plant's gains and their conditioning (learner/LEARNING.md). λ bounds the step
  // where Φ is small (tiny weights, a direction no output reaches).
  projected_error_ = gram_solver_.solve(error);
  weight_step_.noalias() = filtered_jacobian_.transpose() * projected_error_;
  network_.AddToWeights(weight_step_, -spec_.learning_rate);
}

double DisturbanceErrorLearner::Step(const Eigen::Ref<const Eigen::VectorXd>& disturbance,
                                     const Eigen::Ref<const Eigen::VectorXd>& delta_u_disturbance,
                                     bool learn, Eigen::Ref<Eigen::VectorXd> u_network,
                                     const Eigen::Ref<const Eigen::VectorXd>& filtered_error) {
  Demand(delta_u_disturbance.size() == network_.num_outputs(),
         "delta_u_disturbance.size() == num_outputs()");
  Demand(u_network.size() == network_.num_outputs(), "u_network.size() == num_outputs()");
  double squared_error = 0.0;
  if (learn && has_previous_) {
    // Eqs. 12-13: T(k) − U_n(k−1) = ΔU_d(k), in network units.
    output_error_ = delta_u_disturbance.cwiseQuotient(spec_.output_scale);
    squared_error = output_error_.squaredNorm();
    if (spec_.update == LearnerUpdate::kFiltered) {
      LearnFiltered(filtered_error);
    } else {
      // Through the pass that produced U_n(k−1): its inputs and activations, not D(k)'s.
      network_.Backpropagate(passes_[previous_], output_error_, spec_.learning_rate, &workspace_);
    }
  }
  prepared_ = false;  // the weights or the BPP change from here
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
  prepared_ = false;
  bpp_.Restore(memory.bpp);
  previous_ = 0;
  passes_[0].layer_outputs = memory.previous_pass;
  has_previous_ = memory.has_previous;
}

void DisturbanceErrorLearner::Reset() {
  prepared_ = false;
  bpp_.Reset();
  has_previous_ = false;
  previous_ = 0;
}

}  // namespace neurodmc::learner
