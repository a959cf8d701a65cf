#include "controller/dense_qp_solver.h"

#include <Eigen/Cholesky>
#include <Eigen/Householder>
#include <Eigen/Jacobi>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace neurodmc::controller {

// Names of their own: the unity build may put this file in one batch with dmc.cc.
namespace {

constexpr double kQpInfinity = std::numeric_limits<double>::infinity();
constexpr double kQpEpsilon = std::numeric_limits<double>::epsilon();
// A row is met to this fraction of its terms' size: well above the rounding of C x − b
// (about n·ε), well below the 1e-9 a caller can see.
constexpr double kQpFeasibility = 1e-12;
// A violated row whose direction is this close to the span of the active ones (in the H⁻¹
// metric) is dependent: a full step would move x by 1e20 times its violation.
constexpr double kQpDependent = 1e-10;
// Components of R⁻¹d this small against the largest are rounding, not a real decrease.
constexpr double kQpRounding = 1e-14;
// The polished multipliers may be negative to this fraction of the largest.
constexpr double kQpPolishMultiplier = 1e-10;
// A dependent row violated by no more than this fraction of its terms is implied by the
// active rows (a degenerate vertex seen through rounding), not a proof of infeasibility.
constexpr double kQpImplied = 1e-10;

// kRowImplied: left out until the next drop (see AddViolated).
enum QpRowState : signed char { kRowInactive, kRowActive, kRowAbsent, kRowImplied };

void RequireQp(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument("DenseQpSolver: " + message);
}

// Columns a and b of J become c·a + s·b and c·b − s·a (Eigen's vectorized rotation; its
// applyOnTheRight applies the transpose, hence −s).
void RotateQpColumns(Eigen::MatrixXd& j, int a, int b, double c, double s) {
  j.applyOnTheRight(a, b, Eigen::JacobiRotation<double>(c, -s));
}

}  // namespace

const char* ToString(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kIterationLimit:
      return "iteration limit";
    case QpStatus::kBadInput:
      return "bad input";
  }
  return "unknown";
}

DenseQpSolver::DenseQpSolver(const Eigen::MatrixXd& hessian, int max_constraints,
                             int max_iterations) {
  RequireQp(hessian.rows() >= 1, "H must have at least one row");
  RequireQp(hessian.rows() == hessian.cols(), "H must be square, got " +
                                                  std::to_string(hessian.rows()) + " × " +
                                                  std::to_string(hessian.cols()));
  RequireQp(max_constraints >= 0,
            "max_constraints must be ≥ 0, got " + std::to_string(max_constraints));
  RequireQp(max_iterations >= 0,
            "max_iterations must be ≥ 0, got " + std::to_string(max_iterations));
  RequireQp(hessian.allFinite(), "H has a non-finite element");
  const double scale = hessian.cwiseAbs().maxCoeff();
  RequireQp((hessian - hessian.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale,
            "H is not symmetric");
  n_ = static_cast<int>(hessian.rows());
  max_m_ = max_constraints;
  max_iterations_ = max_iterations > 0 ? max_iterations : 4 * (n_ + max_m_);

  const Eigen::LLT<Eigen::MatrixXd> llt(hessian);
  // LLT fails only on a pivot ≤ 0; a pivot at rounding level is as singular.
  RequireQp(llt.info() == Eigen::Success && llt.matrixLLT().diagonal().array().square().minCoeff() >
                                                n_ * kQpEpsilon * hessian.diagonal().maxCoeff(),
            "H is not positive definite");
  lower_ = llt.matrixL();
  j0_ = Eigen::MatrixXd::Identity(n_, n_);
  lower_.transpose().triangularView<Eigen::Upper>().solveInPlace(j0_);  // Lᵀ J₀ = I

  j_ = j0_;
  r_ = Eigen::MatrixXd::Zero(n_, n_);
  for (Eigen::VectorXd* v : {&x_, &d_, &z_, &step_r_, &c_p_, &work_, &x_saved_, &u_saved_, &u_}) {
    *v = Eigen::VectorXd::Zero(n_);
  }
  active_ = Eigen::VectorXi::Zero(n_);
  for (Eigen::VectorXd* v : {&slack_, &norm2_, &norm1_, &row_multipliers_}) {
    *v = Eigen::VectorXd::Zero(max_m_);
  }
  state_ = Eigen::Matrix<signed char, Eigen::Dynamic, 1>::Constant(max_m_, kRowAbsent);
}

QpStatus DenseQpSolver::Solve(const Eigen::Ref<const Eigen::VectorXd>& g,
                              const Eigen::Ref<const Eigen::MatrixXd>& C,
                              const Eigen::Ref<const Eigen::VectorXd>& b,
                              Eigen::Ref<Eigen::VectorXd> x) {
  iterations_ = 0;
  const int m = static_cast<int>(C.rows());
  const bool sizes_ok = g.size() == n_ && x.size() == n_ && m <= max_m_ && b.size() == m &&
                        (m == 0 || C.cols() == n_);
  if (!sizes_ok || !g.allFinite() || !C.allFinite() || b.hasNaN()) {
    num_active_ = 0;
    num_warm_ = 0;
    row_multipliers_.setZero();
    return QpStatus::kBadInput;
  }

  // Which rows take part.
  num_rows_ = m;
  num_implied_ = 0;
  bool infeasible = false;
  norm2_.head(m) = C.rowwise().norm();
  norm1_.head(m) = C.cwiseAbs().rowwise().sum();
  for (int i = 0; i < m; ++i) {
    state_[i] = kRowInactive;
    if (b[i] == -kQpInfinity) {
      state_[i] = kRowAbsent;
    } else if (b[i] == kQpInfinity || norm2_[i] == 0.0) {
      state_[i] = kRowAbsent;
      if (b[i] > 0.0) infeasible = true;  // 0 ≥ b_i fails
    }
  }

  // The unconstrained minimum −H⁻¹g, no constraint active.
  q_ = 0;
  j_ = j0_;
  r_.setZero();
  x_ = -g;
  lower_.triangularView<Eigen::Lower>().solveInPlace(x_);
  lower_.transpose().triangularView<Eigen::Upper>().solveInPlace(x_);

  QpStatus status = infeasible ? QpStatus::kInfeasible : QpStatus::kOptimal;
  if (status == QpStatus::kOptimal && num_warm_ > 0) status = WarmStart(g, C, b);
  while (status == QpStatus::kOptimal) {
    ComputeSlack(C, b);
    const int p = MostViolated(b, x_.lpNorm<Eigen::Infinity>());
    if (p < 0) {
      Polish(g, C, b);
      break;
    }
    if (iterations_ >= max_iterations_) {
      status = QpStatus::kIterationLimit;
      break;
    }
    c_p_ = C.row(p).transpose();
    status = AddViolated(p, b, slack_[p]);
  }

  num_active_ = q_;
  num_warm_ = q_;
  row_multipliers_.setZero();
  for (int k = 0; k < q_; ++k) row_multipliers_[active_[k]] = u_[k];
  x = x_;
  return status;
}

QpStatus DenseQpSolver::WarmStart(const Eigen::Ref<const Eigen::VectorXd>& g,
                                  const Eigen::Ref<const Eigen::MatrixXd>& C,
                                  const Eigen::Ref<const Eigen::VectorXd>& b) {
  // Last solve's rows made active at once, without steps (each row still here and
  // independent of those before it). AddConstraint writes active_[q_] with q_ ≤ k: the
  // list is read ahead of where it is rewritten.
  const int m = static_cast<int>(C.rows());
  const int num_warm = num_warm_;
  for (int k = 0; k < num_warm && iterations_ < max_iterations_; ++k) {
    const int i = active_[k];
    if (i >= m || state_[i] != kRowInactive || q_ == n_) continue;
    c_p_ = C.row(i).transpose();
    d_.noalias() = j_.transpose() * c_p_;
    if (d_.tail(n_ - q_).norm() <= kQpDependent * d_.norm()) continue;
    AddConstraint(i, 0.0);
    ++iterations_;
  }
  // Their equality-constrained minimum is a start for the dual method once every
  // multiplier is ≥ 0: drop the most negative until then.
  for (;;) {
    SolveActiveSet(g, b);
    if (q_ == 0) return QpStatus::kOptimal;
    int most_negative = -1;
    const double tolerance = kQpRounding * u_.head(q_).lpNorm<Eigen::Infinity>();
    for (int k = 0; k < q_; ++k) {
      if (u_[k] < -tolerance && (most_negative < 0 || u_[k] < u_[most_negative])) {
        most_negative = k;
      }
    }
    if (most_negative < 0) {
      u_.head(q_) = u_.head(q_).cwiseMax(0.0);
      return QpStatus::kOptimal;
    }
    if (iterations_ >= max_iterations_) return QpStatus::kIterationLimit;
    DropConstraint(most_negative);
    ++iterations_;
  }
}

QpStatus DenseQpSolver::AddViolated(int p, const Eigen::Ref<const Eigen::VectorXd>& b, double s_p) {
  double u_p = 0.0;  // p's multiplier, grown by each step
  for (;;) {
    // d = Jᵀc; z = J₂d₂ is the primal direction, r = R⁻¹d₁ the multipliers' rate of change.
    d_.noalias() = j_.transpose() * c_p_;
    const int free = n_ - q_;
    const double d2_norm = d_.tail(free).norm();
    const bool dependent = d2_norm <= kQpDependent * d_.norm();
    if (!dependent) z_.noalias() = j_.rightCols(free) * d_.tail(free);
    auto r = step_r_.head(q_);
    r = d_.head(q_);
    r_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r);

    // Partial step: the first active multiplier to reach 0. Full step: p becomes tight.
    double t1 = kQpInfinity;
    int drop = -1;
    const double r_max = q_ > 0 ? r.lpNorm<Eigen::Infinity>() : 0.0;
    for (int k = 0; k < q_; ++k) {
      if (r[k] > kQpRounding * r_max && u_[k] / r[k] < t1) {
        t1 = u_[k] / r[k];
        drop = k;
      }
    }
    // After a partial step rounding may leave p met: it joins with a zero step.
    const double t2 = dependent ? kQpInfinity : std::max(0.0, -s_p) / (d2_norm * d2_norm);
    if (dependent && u_p == 0.0 && Implied(p, b, s_p)) {
      state_[p] = kRowImplied;
      ++num_implied_;
      return QpStatus::kOptimal;
    }
    if (t1 == kQpInfinity && t2 == kQpInfinity) return QpStatus::kInfeasible;
    if (iterations_ >= max_iterations_) return QpStatus::kIterationLimit;

    const double t = std::min(t1, t2);
    if (!dependent) x_.noalias() += t * z_;
    for (int k = 0; k < q_; ++k) u_[k] = std::max(0.0, u_[k] - t * r[k]);
    u_p += t;
    ++iterations_;
    if (t2 <= t1) {
      AddConstraint(p, u_p);
      return QpStatus::kOptimal;
    }
    u_[drop] = 0.0;
    DropConstraint(drop);
    if (!dependent) s_p = c_p_.dot(x_) - b[p];
  }
}

void DenseQpSolver::AddConstraint(int p, double u_p) {
  // One Householder reflection of J₂ folds d₂ into d_q and keeps Jᵀ N = [R; 0] (a third
  // fewer flops than a sweep of Givens rotations, and in matrix-vector form).
  const int free = n_ - q_;
  if (free > 1) {
    auto d2 = d_.tail(free);
    double tau = 0.0;
    double beta = 0.0;
    d2.makeHouseholderInPlace(tau, beta);
    j_.rightCols(free).applyHouseholderOnTheRight(d2.tail(free - 1), tau, work_.data());
    d2[0] = beta;
    d2.tail(free - 1).setZero();
  }
  r_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  active_[q_] = p;
  u_[q_] = u_p;
  state_[p] = kRowActive;
  ++q_;
}

void DenseQpSolver::DropConstraint(int k) {
  state_[active_[k]] = kRowInactive;
  // An implied row may rest on the row dropped: back in the running.
  for (int i = 0; i < num_rows_ && num_implied_ > 0; ++i) {
    if (state_[i] == kRowImplied) {
      state_[i] = kRowInactive;
      --num_implied_;
    }
  }
  for (int j = k; j < q_ - 1; ++j) {
    active_[j] = active_[j + 1];
    u_[j] = u_[j + 1];
    r_.col(j).head(j + 2) = r_.col(j + 1).head(j + 2);
  }
  --q_;
  r_.col(q_).setZero();
  // Columns k.. now have one entry below the diagonal: rotate rows j, j + 1 (and the
  // columns j, j + 1 of J with them) to clear it.
  for (int j = k; j < q_; ++j) {
    if (r_(j + 1, j) == 0.0) continue;
    const double h = std::hypot(r_(j, j), r_(j + 1, j));
    const double c = r_(j, j) / h;
    const double s = r_(j + 1, j) / h;
    r_(j, j) = h;
    r_(j + 1, j) = 0.0;
    for (int col = j + 1; col < q_; ++col) {
      const double a = r_(j, col);
      const double bb = r_(j + 1, col);
      r_(j, col) = c * a + s * bb;
      r_(j + 1, col) = c * bb - s * a;
    }
    RotateQpColumns(j_, j, j + 1, c, s);
  }
}

void DenseQpSolver::SolveActiveSet(const Eigen::Ref<const Eigen::VectorXd>& g,
                                   const Eigen::Ref<const Eigen::VectorXd>& b) {
  // With w = Jᵀg and v = R⁻ᵀ b_A: λ = R⁻¹(v + w₁), x = J [v; −w₂] (the KKT system of the
  // active set, solved through the factors).
  work_.noalias() = j_.transpose() * g;
  const auto r = r_.topLeftCorner(q_, q_);
  for (int k = 0; k < q_; ++k) d_[k] = b[active_[k]];
  r.transpose().triangularView<Eigen::Lower>().solveInPlace(d_.head(q_));
  u_.head(q_) = d_.head(q_) + work_.head(q_);
  r.triangularView<Eigen::Upper>().solveInPlace(u_.head(q_));
  d_.tail(n_ - q_) = -work_.tail(n_ - q_);
  x_.noalias() = j_ * d_;
}

void DenseQpSolver::Polish(const Eigen::Ref<const Eigen::VectorXd>& g,
                           const Eigen::Ref<const Eigen::MatrixXd>& C,
                           const Eigen::Ref<const Eigen::VectorXd>& b) {
  x_saved_ = x_;
  u_saved_.head(q_) = u_.head(q_);
  SolveActiveSet(g, b);
  bool keep = q_ == 0 || u_.head(q_).minCoeff() >=
                             -kQpPolishMultiplier * u_.head(q_).lpNorm<Eigen::Infinity>();
  if (keep) {
    const int m = static_cast<int>(C.rows());
    ComputeSlack(C, b);
    const double x_norm = x_.lpNorm<Eigen::Infinity>();
    for (int i = 0; i < m && keep; ++i) {
      keep = state_[i] != kRowInactive || !Violated(i, b[i], x_norm);
    }
  }
  if (keep) {
    u_.head(q_) = u_.head(q_).cwiseMax(0.0);
  } else {
    x_ = x_saved_;
    u_.head(q_) = u_saved_.head(q_);
  }
}

void DenseQpSolver::ComputeSlack(const Eigen::Ref<const Eigen::MatrixXd>& C,
                                 const Eigen::Ref<const Eigen::VectorXd>& b) {
  if (C.rows() == 0) return;  // C may then be 0 × 0
  slack_.head(C.rows()).noalias() = C * x_;
  slack_.head(C.rows()) -= b;
}

int DenseQpSolver::MostViolated(const Eigen::Ref<const Eigen::VectorXd>& b, double x_norm) const {
  int worst = -1;
  double worst_distance = 0.0;
  for (int i = 0; i < b.size(); ++i) {
    if (state_[i] != kRowInactive || !Violated(i, b[i], x_norm)) continue;
    const double distance = slack_[i] / norm2_[i];
    if (worst < 0 || distance < worst_distance) {
      worst = i;
      worst_distance = distance;
    }
  }
  return worst;
}

bool DenseQpSolver::Implied(int p, const Eigen::Ref<const Eigen::VectorXd>& b, double s_p) const {
  // c_p = N r: with the active rows tight, p's slack is the constant rᵀb_A − b_p, small
  // against the terms that make it up.
  const double x_norm = x_.lpNorm<Eigen::Infinity>();
  double scale = std::abs(b[p]) + norm1_[p] * x_norm;
  for (int k = 0; k < q_; ++k) {
    const int i = active_[k];
    scale += std::abs(step_r_[k]) * (std::abs(b[i]) + norm1_[i] * x_norm);
  }
  return -s_p <= kQpImplied * scale;
}

bool DenseQpSolver::Violated(int i, double b_i, double x_norm) const {
  return slack_[i] < -kQpFeasibility * (std::abs(b_i) + norm1_[i] * x_norm);
}

}  // namespace neurodmc::controller
