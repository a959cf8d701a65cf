#include "controller/network_effect.h"

#include <stdexcept>
#include <string>

namespace neurodmc::controller {

std::vector<Eigen::MatrixXd> NetworkEffect(const StepResponseModel& model,
                                           const Eigen::VectorXd& output_weights,
                                           const Eigen::VectorXd& output_scale,
                                           double tail_fraction) {
  if (output_weights.size() != model.num_outputs()) {
    throw std::invalid_argument("NetworkEffect: " + std::to_string(output_weights.size()) +
                                " output weights for " + std::to_string(model.num_outputs()) +
                                " CVs");
  }
  if (output_scale.size() != model.num_inputs() || !(output_scale.array() > 0.0).all()) {
    throw std::invalid_argument("NetworkEffect: one output scale > 0 per MV");
  }
  const int h = model.horizon;
  std::vector<Eigen::MatrixXd> effect;
  std::vector<double> size;
  effect.reserve(static_cast<std::size_t>(h));
  double total = 0.0;
  for (int j = 1; j <= h; ++j) {
    Eigen::MatrixXd pulse = model.input_step(j);
    if (j > 1) pulse -= model.input_step(j - 1);
    effect.push_back(output_weights.asDiagonal() * pulse * output_scale.asDiagonal());
    size.push_back(effect.back().norm());
    total += size.back();
  }
  // Drop the tail that holds less than tail_fraction of the whole.
  int count = h;
  double tail = 0.0;
  while (count > 1 && tail + size[static_cast<std::size_t>(count - 1)] <= tail_fraction * total) {
    tail += size[static_cast<std::size_t>(count - 1)];
    --count;
  }
  effect.resize(static_cast<std::size_t>(count));
  return effect;
}

}  // namespace neurodmc::controller
