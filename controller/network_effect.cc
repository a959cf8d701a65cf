#include "controller/network_effect.h"

#include <stdexcept>
#include <string>

namespace neurodmc::controller {

namespace {

// Keeps the first responses until the rest of Σ‖A_j‖ is below tail_fraction of the whole.
void DropTail(std::vector<Eigen::MatrixXd>* effect, double tail_fraction) {
  double total = 0.0;
  for (const Eigen::MatrixXd& a : *effect) total += a.norm();
  std::size_t count = effect->size();
  double tail = 0.0;
  while (count > 1 && tail + (*effect)[count - 1].norm() <= tail_fraction * total) {
    tail += (*effect)[count - 1].norm();
    --count;
  }
  effect->resize(count);
}

void RequireSizes(const StepResponseModel& model, const Eigen::VectorXd& output_weights,
                  const Eigen::VectorXd& output_scale) {
  if (output_weights.size() != model.num_outputs()) {
    throw std::invalid_argument("NetworkEffect: " + std::to_string(output_weights.size()) +
                                " output weights for " + std::to_string(model.num_outputs()) +
                                " CVs");
  }
  if (output_scale.size() != model.num_inputs() || !(output_scale.array() > 0.0).all()) {
    throw std::invalid_argument("NetworkEffect: one output scale > 0 per MV");
  }
}

// Every pulse response of the model, W (S_j − S_{j−1}) D, j = 1..horizon: none dropped.
std::vector<Eigen::MatrixXd> Pulses(const StepResponseModel& model,
                                    const Eigen::VectorXd& output_weights,
                                    const Eigen::VectorXd& output_scale) {
  std::vector<Eigen::MatrixXd> pulses;
  pulses.reserve(static_cast<std::size_t>(model.horizon));
  for (int j = 1; j <= model.horizon; ++j) {
    Eigen::MatrixXd pulse = model.input_step(j);
    if (j > 1) pulse -= model.input_step(j - 1);
    pulses.push_back(output_weights.asDiagonal() * pulse * output_scale.asDiagonal());
  }
  return pulses;
}

}  // namespace

std::vector<Eigen::MatrixXd> NetworkEffect(const StepResponseModel& model,
                                           const Eigen::VectorXd& output_weights,
                                           const Eigen::VectorXd& output_scale,
                                           double tail_fraction) {
  RequireSizes(model, output_weights, output_scale);
  std::vector<Eigen::MatrixXd> effect = Pulses(model, output_weights, output_scale);
  DropTail(&effect, tail_fraction);
  return effect;
}

std::vector<Eigen::MatrixXd> ClosedLoopNetworkEffect(const StepResponseModel& model,
                                                     const DmcTuning& tuning,
                                                     const Eigen::VectorXd& output_scale,
                                                     double tail_fraction) {
  RequireSizes(model, tuning.output_weights, output_scale);
  DmcTuning linear = tuning;
  linear.limits = {};
  linear.feedforward = false;
  const int ny = model.num_outputs(), nu = model.num_inputs(), h = model.horizon;
  // All of them: the simulation below convolves up to the horizon. (Through NetworkEffect,
  // whose tail drop removes pulses that are exactly zero, a model that settles exactly
  // within its horizon was read past the end; found by tests/fuzz.)
  const std::vector<Eigen::MatrixXd> pulse =
      Pulses(model, Eigen::VectorXd::Ones(ny), Eigen::VectorXd::Ones(nu));
  const Eigen::VectorXd zero_d = Eigen::VectorXd::Zero(model.num_disturbances());
  const Eigen::VectorXd zero_y = Eigen::VectorXd::Zero(ny), zero_u = Eigen::VectorXd::Zero(nu);
  std::vector<Eigen::MatrixXd> effect(static_cast<std::size_t>(h), Eigen::MatrixXd::Zero(ny, nu));
  for (int m = 0; m < nu; ++m) {
    Dmc dmc(model, linear);
    DmcMoves moves = dmc.MakeMoves();
    std::vector<Eigen::VectorXd> applied;  // U_c + U_n at 0, 1, …
    const Eigen::VectorXd unit = Eigen::VectorXd::Unit(nu, m) * output_scale[m];
    for (int k = 0; k <= h; ++k) {
      // The plant is the model: y(k) = Σ_i (S_i − S_{i−1}) u(k − i).
      Eigen::VectorXd y = Eigen::VectorXd::Zero(ny);
      for (int i = 1; i <= k; ++i) {
        y += pulse[static_cast<std::size_t>(i - 1)] * applied[static_cast<std::size_t>(k - i)];
      }
      if (k >= 1)
        effect[static_cast<std::size_t>(k - 1)].col(m) = tuning.output_weights.cwiseProduct(y);
      if (k == h) break;
      if (dmc.Plan(y, zero_d, zero_y, &moves) != DmcStatus::kOk) {
        throw std::invalid_argument("ClosedLoopNetworkEffect: the DMC refused its own model");
      }
      const Eigen::VectorXd& u_network = k == 0 ? unit : zero_u;
      dmc.Commit(u_network, k == 1 ? unit : zero_u, &moves);
      applied.push_back(moves.u_dmc + u_network);
    }
  }
  DropTail(&effect, tail_fraction);
  return effect;
}

}  // namespace neurodmc::controller
