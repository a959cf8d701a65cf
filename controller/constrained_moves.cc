#include "controller/constrained_moves.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace neurodmc::controller {

namespace {

// How far inside a hard MV limit the moves stay (see FillBounds).
double Margin(double limit) { return std::isfinite(limit) ? 1e-9 * (1.0 + std::abs(limit)) : 0.0; }

// H = 2(AᵀΓ²A + Λ²) over the moves, 2w over the slacks (block diagonal).
Eigen::MatrixXd Hessian(const Eigen::MatrixXd& a, const Eigen::VectorXd& gamma_stacked,
                        const Eigen::VectorXd& lambda_stacked,
                        const Eigen::VectorXd& slack_weight) {
  const Eigen::Index moves = a.cols();
  const Eigen::Index n = moves + slack_weight.size();
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  h.topLeftCorner(moves, moves) = 2.0 * a.transpose() * gamma_stacked.cwiseAbs2().asDiagonal() * a;
  h.topLeftCorner(moves, moves).diagonal() += 2.0 * lambda_stacked.cwiseAbs2();
  h.bottomRightCorner(slack_weight.size(), slack_weight.size()).diagonal() = 2.0 * slack_weight;
  return h;
}

}  // namespace

ConstrainedMoves::ConstrainedMoves(const Eigen::MatrixXd& dynamic_matrix,
                                   const Eigen::VectorXd& gamma, const Eigen::VectorXd& lambda,
                                   MoveLimits limits, int num_outputs, int num_inputs)
    : limits_(std::move(limits)),
      ny_(num_outputs),
      nu_(num_inputs),
      p_(static_cast<int>(dynamic_matrix.rows()) / num_outputs),
      n_(static_cast<int>(dynamic_matrix.cols())),
      slacks_(limits_.has_outputs() ? num_outputs : 0),
      u_origin_(Eigen::VectorXd::Zero(num_inputs)),
      y_origin_(Eigen::VectorXd::Zero(num_outputs)),
      solver_(Hessian(dynamic_matrix, gamma.replicate(p_, 1), lambda.replicate(n_ / num_inputs, 1),
                      slacks_ > 0 ? limits_.y_weight : Eigen::VectorXd()),
              (limits_.has_inputs() ? 4 * n_ : 0) + (slacks_ > 0 ? 2 * p_ * ny_ + ny_ : 0)) {
  const int moves = n_ / nu_;  // N
  weighted_a_t_ =
      -2.0 * dynamic_matrix.transpose() * gamma.replicate(p_, 1).cwiseAbs2().asDiagonal();
  c_ = Eigen::MatrixXd::Zero(solver_.max_constraints(), n_ + slacks_);
  int row = 0;
  if (limits_.has_inputs()) {
    for (int j = 0; j < moves; ++j) {  // U(k+j) = base + ΔU(k) + … + ΔU(k+j) in range
      for (int i = 0; i < nu_; ++i, row += 2) {
        for (int t = 0; t <= j; ++t) {
          c_(row, t * nu_ + i) = 1.0;
          c_(row + 1, t * nu_ + i) = -1.0;
        }
      }
    }
    for (int j = 0; j < moves; ++j) {  // |ΔU(k+j)| within the rate
      for (int i = 0; i < nu_; ++i, row += 2) {
        c_(row, j * nu_ + i) = 1.0;
        c_(row + 1, j * nu_ + i) = -1.0;
      }
    }
  }
  if (slacks_ > 0) {
    for (int p = 0; p < p_; ++p) {  // y_min − ε ≤ ŷ(k+p+1) ≤ y_max + ε
      for (int c = 0; c < ny_; ++c, row += 2) {
        c_.row(row).head(n_) = dynamic_matrix.row(p * ny_ + c);
        c_.row(row + 1).head(n_) = -dynamic_matrix.row(p * ny_ + c);
        c_(row, n_ + c) = 1.0;
        c_(row + 1, n_ + c) = 1.0;
      }
    }
    for (int c = 0; c < ny_; ++c, ++row) c_(row, n_ + c) = 1.0;  // ε ≥ 0
  }
  b_ = Eigen::VectorXd::Zero(row);
  g_ = Eigen::VectorXd::Zero(n_ + slacks_);
  if (slacks_ > 0) g_.tail(slacks_) = limits_.y_weight;  // the linear part: an exact penalty
  x_ = Eigen::VectorXd::Zero(n_ + slacks_);
}

void ConstrainedMoves::SetOrigin(const Eigen::Ref<const Eigen::VectorXd>& u_origin,
                                 const Eigen::Ref<const Eigen::VectorXd>& y_origin) {
  u_origin_ = u_origin;
  y_origin_ = y_origin;
}

void ConstrainedMoves::FillBounds(const Eigen::Ref<const Eigen::VectorXd>& error,
                                  const Eigen::Ref<const Eigen::VectorXd>& setpoint,
                                  const Eigen::Ref<const Eigen::VectorXd>& u_dmc_before,
                                  const Eigen::Ref<const Eigen::VectorXd>& u_network,
                                  const Eigen::Ref<const Eigen::VectorXd>& u_network_before) {
  const int moves = n_ / nu_;
  int row = 0;
  if (limits_.has_inputs()) {
    for (int j = 0; j < moves; ++j) {
      for (int i = 0; i < nu_; ++i, row += 2) {
        const double base = u_origin_[i] + u_dmc_before[i] + u_network[i];
        // A hair inside the range: the plant adds u_op and the deviation again, and a
        // feed that rounds to −4e-16 is a negative feed.
        b_[row] = limits_.u_min[i] + Margin(limits_.u_min[i]) - base;
        b_[row + 1] = base - (limits_.u_max[i] - Margin(limits_.u_max[i]));
      }
    }
    for (int j = 0; j < moves; ++j) {
      for (int i = 0; i < nu_; ++i, row += 2) {
        // The first move of U also carries the network's change.
        const double network_move = j == 0 ? u_network[i] - u_network_before[i] : 0.0;
        b_[row] = -limits_.rate[i] - network_move;
        b_[row + 1] = -limits_.rate[i] + network_move;
      }
    }
  }
  if (slacks_ > 0) {
    for (int p = 0; p < p_; ++p) {
      for (int c = 0; c < ny_; ++c, row += 2) {
        const double predicted = setpoint[c] - error[p * ny_ + c];  // Ŷ*(k+p+1) + d̂
        b_[row] = limits_.y_min[c] - y_origin_[c] - predicted;
        b_[row + 1] = predicted - (limits_.y_max[c] - y_origin_[c]);
      }
    }
    for (int c = 0; c < ny_; ++c, ++row) b_[row] = 0.0;
  }
}

ConstrainedMove ConstrainedMoves::Solve(
    const Eigen::Ref<const Eigen::VectorXd>& error,
    const Eigen::Ref<const Eigen::VectorXd>& setpoint,
    const Eigen::Ref<const Eigen::VectorXd>& u_dmc_before,
    const Eigen::Ref<const Eigen::VectorXd>& u_network,
    const Eigen::Ref<const Eigen::VectorXd>& u_network_before,
    const Eigen::Ref<const Eigen::VectorXd>& unconstrained_first,
    Eigen::Ref<Eigen::VectorXd> first_move) {
  FillBounds(error, setpoint, u_dmc_before, u_network, u_network_before);
  g_.head(n_).noalias() = weighted_a_t_ * error;
  ConstrainedMove result;
  result.status = solver_.Solve(g_, c_, b_, x_);
  if (result.status != QpStatus::kOptimal) {
    first_move = unconstrained_first;
    Clip(u_dmc_before, u_network, u_network_before, first_move);
    result.fallback = true;
    result.constrained = true;
    solver_.ClearWarmStart();
    return result;
  }
  first_move = x_.head(nu_);
  // Active rows other than ε ≥ 0 (which is active whenever no CV limit binds).
  const int slack_rows = slacks_;
  for (int a = 0; a < solver_.num_active(); ++a) {
    if (solver_.active_set()[a] < static_cast<int>(b_.size()) - slack_rows) {
      result.constrained = true;
      break;
    }
  }
  return result;
}

void ConstrainedMoves::Clip(const Eigen::Ref<const Eigen::VectorXd>& u_dmc_before,
                            const Eigen::Ref<const Eigen::VectorXd>& u_network,
                            const Eigen::Ref<const Eigen::VectorXd>& u_network_before,
                            Eigen::Ref<Eigen::VectorXd> first_move) const {
  if (!limits_.has_inputs()) return;
  for (int i = 0; i < nu_; ++i) {
    const double network_move = u_network[i] - u_network_before[i];
    double move =
        std::clamp(first_move[i], -limits_.rate[i] - network_move, limits_.rate[i] - network_move);
    const double base = u_origin_[i] + u_dmc_before[i] + u_network[i];
    move = std::clamp(move, limits_.u_min[i] + Margin(limits_.u_min[i]) - base,
                      limits_.u_max[i] - Margin(limits_.u_max[i]) - base);  // hard range last
    first_move[i] = move;
  }
}

}  // namespace neurodmc::controller
