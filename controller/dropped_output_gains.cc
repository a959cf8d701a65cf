#include "controller/dropped_output_gains.h"

#include <Eigen/QR>
#include <bitset>
#include <limits>
#include <stdexcept>
#include <string>

#include "controller/gain_problem.h"

namespace neurodmc::controller {

DroppedOutputGains::DroppedOutputGains(const Eigen::MatrixXd& dynamic_matrix,
                                       const Eigen::VectorXd& gamma, const Eigen::VectorXd& lambda,
                                       const MoveLimits& limits, int prediction_horizon,
                                       int control_horizon, OutputMask droppable)
    : droppable_(droppable) {
  const int ny = static_cast<int>(gamma.size());
  const int nu = static_cast<int>(lambda.size());
  const int p = prediction_horizon;
  const int n = control_horizon;
  if (ny > kMaxOutputs || (ny < kMaxOutputs && (droppable >> ny) != 0)) {
    throw std::invalid_argument("Dmc: a CV that may be dropped is not one of the " +
                                std::to_string(ny) + " CVs");
  }
  const int count = static_cast<int>(std::bitset<32>(droppable).count());
  if (count > kMaxDroppable) {
    throw std::invalid_argument("Dmc: at most " + std::to_string(kMaxDroppable) +
                                " CVs may be dropped (one set of gains per subset), got " +
                                std::to_string(count));
  }
  const OutputMask all = ny == kMaxOutputs ? ~OutputMask{0} : (OutputMask{1} << ny) - 1;
  // Every subset of `droppable`: the standard walk over the submasks of a mask.
  for (OutputMask subset = droppable; subset != 0; subset = (subset - 1) & droppable) {
    if (subset == all) continue;  // no CV left: the controller holds (BAD_VALUES.md)
    Eigen::VectorXd kept = gamma;
    for (int i = 0; i < ny; ++i) {
      if (subset & (OutputMask{1} << i)) kept[i] = 0.0;
    }
    const GainProblem problem = MakeGainProblem(dynamic_matrix, kept, lambda, p, n);
    // Minimum norm: with Λ = 0 and fewer CVs left than MVs the moves are not unique.
    const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(problem.matrix);
    const Eigen::MatrixXd gain = cod.solve(problem.right);
    Gains gains;
    gains.dropped = subset;
    gains.first_move = gain.topRows(nu);
    gains.summed_first_move = Eigen::MatrixXd::Zero(nu, ny);
    for (int i = 0; i < p; ++i) gains.summed_first_move += gains.first_move.middleCols(i * ny, ny);
    if (!limits.empty()) {
      // A dropped CV's limits go with it: its prediction is no longer checked by readings.
      MoveLimits reduced = limits;
      constexpr double kNoLimit = std::numeric_limits<double>::infinity();
      for (int i = 0; i < ny; ++i) {
        if (!(subset & (OutputMask{1} << i))) continue;
        if (reduced.y_min.size() == ny) reduced.y_min[i] = -kNoLimit;
        if (reduced.y_max.size() == ny) reduced.y_max[i] = kNoLimit;
      }
      try {
        gains.constrained.emplace(dynamic_matrix, kept, lambda, reduced, ny, nu);
      } catch (const std::exception& e) {
        throw std::invalid_argument(
            std::string("Dmc: without the CVs that may be dropped, the constrained problem "
                        "cannot be set up (give move_suppression > 0): ") +
            e.what());
      }
    }
    gains_.push_back(std::move(gains));
  }
}

const DroppedOutputGains::Gains* DroppedOutputGains::Find(OutputMask dropped) const {
  for (const Gains& gains : gains_) {
    if (gains.dropped == dropped) return &gains;
  }
  return nullptr;
}

DroppedOutputGains::Gains* DroppedOutputGains::Find(OutputMask dropped) {
  for (Gains& gains : gains_) {
    if (gains.dropped == dropped) return &gains;
  }
  return nullptr;
}

void DroppedOutputGains::SetOrigin(const Eigen::Ref<const Eigen::VectorXd>& u_origin,
                                   const Eigen::Ref<const Eigen::VectorXd>& y_origin) {
  for (Gains& gains : gains_) {
    if (gains.constrained) gains.constrained->SetOrigin(u_origin, y_origin);
  }
}

}  // namespace neurodmc::controller
