#include "plant/transfer_function_matrix.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace neurodmc::plant {

double FirstOrderDeadTime::StepResponse(double t) const {
  if (t <= dead_time) return 0.0;
  return -gain * std::expm1(-(t - dead_time) / time_constant);
}

TransferFunctionMatrix::TransferFunctionMatrix(int num_outputs, int num_inputs,
                                               int num_disturbances,
                                               std::vector<FirstOrderDeadTime> elements)
    : num_outputs_(num_outputs),
      num_inputs_(num_inputs),
      num_disturbances_(num_disturbances),
      elements_(std::move(elements)) {
  if (num_outputs < 1 || num_inputs < 1 || num_disturbances < 0) {
    throw std::invalid_argument(
        "TransferFunctionMatrix needs ≥ 1 output and ≥ 1 input and ≥ 0 "
        "disturbances, got " +
        std::to_string(num_outputs) + " × (" + std::to_string(num_inputs) + " + " +
        std::to_string(num_disturbances) + ")");
  }
  const std::size_t expected = static_cast<std::size_t>(num_outputs * num_columns());
  if (elements_.size() != expected) {
    throw std::invalid_argument("TransferFunctionMatrix of " + std::to_string(num_outputs) + " × " +
                                std::to_string(num_columns()) + " needs " +
                                std::to_string(expected) + " elements, got " +
                                std::to_string(elements_.size()));
  }
  for (int row = 0; row < num_outputs_; ++row) {
    for (int column = 0; column < num_columns(); ++column) {
      const FirstOrderDeadTime& e = at(row, column);
      const std::string where =
          "element (" + std::to_string(row + 1) + ", " + std::to_string(column + 1) + ")";
      if (!std::isfinite(e.gain) || !std::isfinite(e.time_constant) ||
          !std::isfinite(e.dead_time)) {
        throw std::invalid_argument(where + " has a non-finite value");
      }
      if (e.time_constant <= 0.0) {
        throw std::invalid_argument(where + ": time constant must be > 0, got " +
                                    std::to_string(e.time_constant));
      }
      if (e.dead_time < 0.0) {
        throw std::invalid_argument(where + ": dead time must be ≥ 0, got " +
                                    std::to_string(e.dead_time));
      }
    }
  }
}

}  // namespace neurodmc::plant
