#pragma once

#include <Eigen/Core>

namespace neurodmc::metrics {

/// Every signal of a run, one row per sample (deviation variables).
struct Trace {
  Eigen::VectorXd time;  ///< time within the cycle
  Eigen::MatrixXd y, r, d, u, u_dmc, u_network, delta_u_model, delta_u_disturbance;

  void Resize(int samples, int ny, int nu, int nd);
};

}  // namespace neurodmc::metrics
