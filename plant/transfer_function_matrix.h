#pragma once

#include <vector>

namespace neurodmc::plant {

/// One first-order-plus-dead-time element: gain · e^{-dead_time·s} / (time_constant·s + 1).
struct FirstOrderDeadTime {
  double gain = 0.0;
  double time_constant = 1.0;  ///< > 0, in the plant's time unit
  double dead_time = 0.0;      ///< ≥ 0, in the plant's time unit; need not be whole samples

  /// The analytic unit-step response at time t ≥ 0 (zero up to the dead time).
  double StepResponse(double t) const;
};

/// An ny × (nu + nd) matrix of FOPDT elements: column j < nu is MV j, column nu + i is
/// measured disturbance i. Any size; nothing assumes 2 × 2 or one disturbance.
class TransferFunctionMatrix {
 public:
  /// elements is row-major: elements[row * (nu + nd) + column].
  /// @throws std::invalid_argument on wrong sizes, a non-finite value, a time constant ≤ 0
  /// or a negative dead time; the message names the element.
  TransferFunctionMatrix(int num_outputs, int num_inputs, int num_disturbances,
                         std::vector<FirstOrderDeadTime> elements);

  int num_outputs() const { return num_outputs_; }
  int num_inputs() const { return num_inputs_; }
  int num_disturbances() const { return num_disturbances_; }
  int num_columns() const { return num_inputs_ + num_disturbances_; }
  const FirstOrderDeadTime& at(int output, int column) const {
    return elements_[static_cast<std::size_t>(output * num_columns() + column)];
  }

 private:
  int num_outputs_;
  int num_inputs_;
  int num_disturbances_;
  std::vector<FirstOrderDeadTime> elements_;
};

}  // namespace neurodmc::plant
