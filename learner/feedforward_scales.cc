#include "learner/feedforward_scales.h"

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace neurodmc::learner {

FeedforwardScales ScalesFromSteadyState(const Eigen::MatrixXd& input_gain,
                                        const Eigen::MatrixXd& disturbance_gain,
                                        const Eigen::VectorXd& disturbance_range, double margin,
                                        double floor_fraction) {
  const Eigen::Index ny = input_gain.rows(), nu = input_gain.cols();
  const Eigen::Index nd = disturbance_gain.cols();
  if (ny < 1 || nu < 1 || disturbance_gain.rows() != ny || nd < 1 ||
      disturbance_range.size() != nd) {
    throw std::invalid_argument(
        "ScalesFromSteadyState: G(0) is " + std::to_string(ny) + "x" + std::to_string(nu) +
        ", G_d(0) " + std::to_string(disturbance_gain.rows()) + "x" + std::to_string(nd) +
        " and the range has " + std::to_string(disturbance_range.size()) + " entries");
  }
  if (!(disturbance_range.array() > 0.0).all() || !disturbance_range.allFinite()) {
    throw std::invalid_argument("ScalesFromSteadyState: every disturbance range must be > 0");
  }
  if (!input_gain.allFinite() || !disturbance_gain.allFinite()) {
    throw std::invalid_argument("ScalesFromSteadyState: the gains must be finite");
  }
  FeedforwardScales s;
  // The pseudo-inverse drops the directions G(0) cannot move (σ below 1e-9 σ_max): no MV
  // can cancel a disturbance there, so none is asked to.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(input_gain,
                                              Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  const double cutoff = 1e-9 * sigma(0);
  s.rank = 0;
  Eigen::VectorXd inverse_sigma = Eigen::VectorXd::Zero(sigma.size());
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    if (sigma(i) > cutoff) {
      inverse_sigma(i) = 1.0 / sigma(i);
      ++s.rank;
    }
  }
  s.condition = s.rank == std::min(ny, nu) && sigma(0) > 0.0
                    ? sigma(0) / sigma(sigma.size() - 1)
                    : std::numeric_limits<double>::infinity();
  s.feedforward_gain =
      -(svd.matrixV() * inverse_sigma.asDiagonal() * svd.matrixU().transpose() * disturbance_gain);
  s.largest_feedforward = s.feedforward_gain.cwiseAbs() * disturbance_range;
  const double largest = s.largest_feedforward.maxCoeff();
  if (!(largest > 0.0) || !std::isfinite(largest)) {
    throw std::invalid_argument(
        "ScalesFromSteadyState: no MV needs a feedforward (G(0)⁺ G_d(0) = 0): the measured "
        "disturbances move no CV the MVs can reach at steady state; set learner.output_scale");
  }
  s.output_scale = (margin * s.largest_feedforward).cwiseMax(floor_fraction * margin * largest);
  s.disturbance_scale = disturbance_range;
  return s;
}

}  // namespace neurodmc::learner
