#pragma once

#include <Eigen/Core>

namespace neurodmc::controller {

/// Where the controller's deviation variables are taken from. A real process publishes
/// absolute engineering values; the DMC and the network work in deviations from this point:
/// y_dev = y − outputs, d_dev = d − disturbances, and the MVs sent are inputs + u_dev.
struct OperatingPoint {
  Eigen::VectorXd outputs;       ///< CVs, one per output
  Eigen::VectorXd inputs;        ///< MVs the plant runs at when the controller takes over
  Eigen::VectorXd disturbances;  ///< measured disturbances, one per disturbance
  /// Take `outputs` (and `disturbances`) from the first usable sample instead: a bumpless
  /// start from wherever the plant is.
  bool capture_outputs = false;
  bool capture_disturbances = false;
  /// Take `inputs` from the first applied-MV readback (idl/README.md): the controller starts
  /// from the MVs the plant runs at. A measurement without readback is then refused.
  bool capture_inputs = false;

  /// The all-zero point: the wire carries deviations (the in-process experiments).
  static OperatingPoint Zero(int num_outputs, int num_inputs, int num_disturbances) {
    return {Eigen::VectorXd::Zero(num_outputs),
            Eigen::VectorXd::Zero(num_inputs),
            Eigen::VectorXd::Zero(num_disturbances),
            false,
            false,
            false};
  }
};

}  // namespace neurodmc::controller
