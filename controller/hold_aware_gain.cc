#include "controller/hold_aware_gain.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace neurodmc::controller {

Eigen::MatrixXd HoldAwareGain(const StepResponseModel& model, const DmcTuning& tuning,
                              double loss) {
  const int p = tuning.prediction_horizon;
  const int n = tuning.control_horizon;
  const int ny = model.num_outputs();
  const int nu = model.num_inputs();
  if (!(loss >= 0.0 && loss < 1.0))
    throw std::invalid_argument("HoldAwareGain: loss not in [0, 1)");
  if (n < 1 || n > p || p > model.horizon || tuning.output_weights.size() != ny ||
      tuning.move_suppression.size() != nu) {
    throw std::invalid_argument("HoldAwareGain: the tuning does not fit the model");
  }
  const Eigen::VectorXd gamma2 = tuning.output_weights.array().square();
  // Column block of A for a move that reaches the plant at sample t: S_{i−t+1} in row block
  // i ≥ t (Ŷ(k + 1 + i)), zero above.
  auto column = [&](int t, Eigen::MatrixXd* block) {
    block->setZero();
    for (int i = t; i < p; ++i) block->middleRows(i * ny, ny) = model.input_step(i - t + 1);
  };
  std::vector<Eigen::MatrixXd> columns(static_cast<std::size_t>(p),
                                       Eigen::MatrixXd::Zero(p * ny, nu));
  std::vector<Eigen::MatrixXd> weighted(static_cast<std::size_t>(p));  // Γ² A_t
  for (int t = 0; t < p; ++t) {
    const std::size_t tt = static_cast<std::size_t>(t);
    column(t, &columns[tt]);
    weighted[tt] = gamma2.replicate(p, 1).asDiagonal() * columns[tt];
  }
  // C(t, t') = A_t^T Γ² A_t', from the last samples back: C(t, t') = C(t + 1, t' + 1) +
  // S_{P−t}^T Γ² S_{P−t'} (the row block of sample P − 1), and C = 0 past P.
  std::vector<Eigen::MatrixXd> cross(static_cast<std::size_t>(p * p));
  for (int t = p - 1; t >= 0; --t) {
    for (int s = p - 1; s >= 0; --s) {
      Eigen::MatrixXd& c = cross[static_cast<std::size_t>(t * p + s)];
      c = model.input_step(p - t).transpose() * gamma2.asDiagonal() * model.input_step(p - s);
      if (t + 1 < p && s + 1 < p) c += cross[static_cast<std::size_t>((t + 1) * p + s + 1)];
    }
  }
  // t_m, the sample move m reaches the plant: the first arrival at or after m, so
  // P(t_m = t) = loss^(t − m) (1 − loss) for t ≥ m; past P it has no effect. For m < m', t_m'
  // is t_m when t_m ≥ m', and otherwise the first arrival from m' on, independent of t_m.
  auto arrives_at = [&](int m, int t) { return std::pow(loss, t - m) * (1.0 - loss); };
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n * nu, n * nu);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n * nu, p * ny);
  for (int m = 0; m < n; ++m) {
    for (int t = m; t < p; ++t) {
      const double w = arrives_at(m, t);
      const std::size_t tt = static_cast<std::size_t>(t);
      g.middleRows(m * nu, nu) += w * weighted[tt].transpose();
      h.block(m * nu, m * nu, nu, nu) += w * cross[tt * static_cast<std::size_t>(p) + tt];
      for (int later = m + 1; later < n; ++later) {
        Eigen::MatrixXd both = Eigen::MatrixXd::Zero(nu, nu);
        if (t >= later) {
          both = w * cross[tt * static_cast<std::size_t>(p) + tt];
        } else {
          for (int s = later; s < p; ++s) {
            both += w * arrives_at(later, s) *
                    cross[tt * static_cast<std::size_t>(p) + static_cast<std::size_t>(s)];
          }
        }
        h.block(m * nu, later * nu, nu, nu) += both;
        h.block(later * nu, m * nu, nu, nu) += both.transpose();
      }
    }
  }
  h.diagonal() += tuning.move_suppression.array().square().replicate(n, 1).matrix();
  return h.ldlt().solve(g);
}

}  // namespace neurodmc::controller
