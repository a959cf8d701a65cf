#include "controller/dense_qp_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "tests/support/malloc_counter.h"
#include "tests/support/sanitizer.h"

namespace neurodmc::controller {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The sanitizer run checks memory, not numbers, and is some 40 times slower: it takes the
// first fifth of the random problems and times only a few solves.
#if defined(NEURODMC_SANITIZER)
constexpr int kRandomProblems = 200;
constexpr int kTimedSolves = 3;
#else
constexpr int kRandomProblems = 1000;
constexpr int kTimedSolves = 200;
#endif
using Rng = std::mt19937_64;

double Uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
int UniformInt(Rng& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
Eigen::VectorXd Gaussian(Rng& rng, int n) {
  std::normal_distribution<double> normal;
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = normal(rng);
  return v;
}

// Q diag(λ) Qᵀ, Q a random orthogonal matrix, λ from 1 to cond (log-uniform between), all
// times a random magnitude.
Eigen::MatrixXd RandomSpd(Rng& rng, int n, double cond) {
  Eigen::MatrixXd a(n, n);
  for (int j = 0; j < n; ++j) a.col(j) = Gaussian(rng, n);
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ();
  Eigen::VectorXd eigenvalues(n);
  for (int i = 0; i < n; ++i) eigenvalues[i] = std::pow(cond, Uniform(rng, 0.0, 1.0));
  eigenvalues[0] = 1.0;
  if (n > 1) eigenvalues[n - 1] = cond;
  eigenvalues *= std::pow(10.0, Uniform(rng, -1.0, 1.0));
  const Eigen::MatrixXd h = q * eigenvalues.asDiagonal() * q.transpose();
  return 0.5 * (h + h.transpose());
}

struct Problem {
  Eigen::MatrixXd h;
  Eigen::VectorXd g;
  Eigen::MatrixXd c;
  Eigen::VectorXd b;
};

// Rows met at a point drawn first: box-like rows (±s·e_j), general Gaussian rows, and
// rows dependent on earlier ones (a positive multiple, or a combination of two with signed
// weights, which may be a row's negative: with it, an equality). A quarter
// of the rows pass through that point; some rows are absent (b = −∞). With `degenerate`,
// g makes the point itself optimal with the rows through it active, more than n of them
// when m is large.
Problem RandomProblem(Rng& rng, int n, int m, double cond, bool degenerate) {
  Problem p;
  p.h = RandomSpd(rng, n, cond);
  const Eigen::VectorXd feasible = Gaussian(rng, n);
  p.c = Eigen::MatrixXd::Zero(m, n);
  p.b = Eigen::VectorXd::Zero(m);
  std::exponential_distribution<double> exponential(1.0);
  for (int i = 0; i < m; ++i) {
    const double kind = Uniform(rng, 0.0, 1.0);
    if (kind < 0.35) {
      p.c(i, UniformInt(rng, 0, n - 1)) =
          (Uniform(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, Uniform(rng, -1.0, 1.0));
    } else if (kind < 0.9 || i < 2) {
      p.c.row(i) = Gaussian(rng, n).transpose();
    } else if (kind < 0.95) {
      p.c.row(i) = Uniform(rng, 0.1, 10.0) * p.c.row(UniformInt(rng, 0, i - 1));
    } else {
      p.c.row(i) = Uniform(rng, -2.0, 2.0) * p.c.row(UniformInt(rng, 0, i - 1)) +
                   Uniform(rng, -2.0, 2.0) * p.c.row(UniformInt(rng, 0, i - 1));
    }
    const double slack = Uniform(rng, 0.0, 1.0) < 0.25 ? 0.0 : exponential(rng);
    p.b[i] = p.c.row(i).dot(feasible) - slack;
  }
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m);
  for (int i = 0; i < m; ++i) {
    if (Uniform(rng, 0.0, 1.0) < 0.05) {
      p.b[i] = -kInf;
    } else if (degenerate && p.c.row(i).dot(feasible) == p.b[i]) {
      lambda[i] = Uniform(rng, 0.0, 1.0) < 0.2 ? 0.0 : exponential(rng);
    }
  }
  const double kind = Uniform(rng, 0.0, 1.0);
  if (degenerate) {
    p.g = -p.h * feasible + p.c.transpose() * lambda;
  } else if (kind < 0.7) {
    p.g = -p.h * (3.0 * Gaussian(rng, n));  // the unconstrained minimum about O(1)
  } else {
    p.g = std::pow(10.0, Uniform(rng, -1.0, 2.0)) * Gaussian(rng, n);
  }
  return p;
}

double InfNorm(const Eigen::MatrixXd& a) {  // the induced ∞-norm, max row sum
  return a.size() == 0 ? 0.0 : a.cwiseAbs().rowwise().sum().maxCoeff();
}

// The KKT residuals, each scaled by the size of its terms (the scaling rule):
//   stationarity     ‖Hx + g − Cᵀλ‖∞ / (‖H‖∞‖x‖∞ + ‖g‖∞ + ‖Cᵀ‖∞‖λ‖∞)
//   feasibility      max over rows of max(0, −(Cx − b)ᵢ) / sᵢ,  sᵢ = |bᵢ| + ‖cᵢ‖₁‖x‖∞
//   multipliers      max over rows of max(0, −λᵢ) / ‖λ‖∞ (and λᵢ = 0 on absent rows)
//   complementarity  max over rows with λᵢ > 0 of |λᵢ (Cx − b)ᵢ| / (λᵢ sᵢ)
// (a scale of 0 leaves the residual unscaled). Every one must be ≤ 1e-9.
struct Kkt {
  double stationarity = 0.0;
  double feasibility = 0.0;
  double multipliers = 0.0;
  double complementarity = 0.0;
  double Worst() const {
    return std::max({stationarity, feasibility, multipliers, complementarity});
  }
  void Accumulate(const Kkt& other) {
    stationarity = std::max(stationarity, other.stationarity);
    feasibility = std::max(feasibility, other.feasibility);
    multipliers = std::max(multipliers, other.multipliers);
    complementarity = std::max(complementarity, other.complementarity);
  }
};

double Scaled(double residual, double scale) { return scale > 0.0 ? residual / scale : residual; }

Kkt KktResiduals(const Problem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda) {
  Kkt kkt;
  const int m = static_cast<int>(p.c.rows());
  const double x_norm = x.lpNorm<Eigen::Infinity>();
  const double lambda_norm = m > 0 ? lambda.lpNorm<Eigen::Infinity>() : 0.0;
  const Eigen::VectorXd stationarity = p.h * x + p.g - p.c.transpose() * lambda;
  kkt.stationarity = Scaled(stationarity.lpNorm<Eigen::Infinity>(),
                            InfNorm(p.h) * x_norm + p.g.lpNorm<Eigen::Infinity>() +
                                InfNorm(p.c.transpose()) * lambda_norm);
  for (int i = 0; i < m; ++i) {
    if (p.b[i] == -kInf) {
      kkt.multipliers = std::max(kkt.multipliers, std::abs(lambda[i]) > 0.0 ? 1.0 : 0.0);
      continue;
    }
    const double slack = p.c.row(i).dot(x) - p.b[i];
    const double scale = std::abs(p.b[i]) + p.c.row(i).lpNorm<1>() * x_norm;
    kkt.feasibility = std::max(kkt.feasibility, Scaled(std::max(0.0, -slack), scale));
    kkt.multipliers = std::max(kkt.multipliers, Scaled(std::max(0.0, -lambda[i]), lambda_norm));
    if (lambda[i] > 0.0) {
      kkt.complementarity =
          std::max(kkt.complementarity, Scaled(std::abs(lambda[i] * slack), lambda[i] * scale));
    }
  }
  return kkt;
}

double Objective(const Problem& p, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(p.h * x) + p.g.dot(x);
}

// ‖a − b‖∞ against the larger of 1 and ‖b‖∞.
double RelativeDifference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / std::max(1.0, b.lpNorm<Eigen::Infinity>());
}

struct Solution {
  QpStatus status = QpStatus::kBadInput;
  Eigen::VectorXd x;
  Eigen::VectorXd lambda;  // per row
  int iterations = 0;
};

Solution SolveWith(DenseQpSolver& solver, const Problem& p) {
  Solution s;
  s.x = Eigen::VectorXd::Zero(p.h.rows());
  s.status = solver.Solve(p.g, p.c, p.b, s.x);
  s.lambda = solver.row_multipliers().head(p.c.rows());
  s.iterations = solver.iterations();
  return s;
}

Solution SolveCold(const Problem& p) {
  DenseQpSolver solver(p.h, static_cast<int>(p.c.rows()));
  return SolveWith(solver, p);
}

// The active set the solver reports agrees with its per-row multipliers.
void ExpectConsistentActiveSet(const DenseQpSolver& solver, int m) {
  Eigen::VectorXd from_set = Eigen::VectorXd::Zero(solver.max_constraints());
  for (int k = 0; k < solver.num_active(); ++k) {
    const int row = solver.active_set()[k];
    ASSERT_GE(row, 0);
    ASSERT_LT(row, m);
    EXPECT_GE(solver.multipliers()[k], 0.0);
    from_set[row] = solver.multipliers()[k];
  }
  EXPECT_EQ(from_set, solver.row_multipliers());
}

TEST(DenseQpSolverTest, StatusNames) {
  EXPECT_STREQ(ToString(QpStatus::kOptimal), "optimal");
  EXPECT_STREQ(ToString(QpStatus::kInfeasible), "infeasible");
  EXPECT_STREQ(ToString(QpStatus::kIterationLimit), "iteration limit");
  EXPECT_STREQ(ToString(QpStatus::kBadInput), "bad input");
}

// 1. KKT to 1e-9 (scaled as KktResiduals says) on 1000 seeded random feasible problems
// (200 under the sanitizers).
TEST(DenseQpSolverTest, RandomProblemsMeetKktConditions) {
  Rng rng(20240611);
  Kkt worst;
  int worst_problem = -1;
  double worst_value = 0.0;
  long total_iterations = 0;
  int max_active = 0;
  for (int trial = 0; trial < kRandomProblems; ++trial) {
    // Every tenth problem is the QDMC size, 10 MVs × 10 moves.
    const int n = trial % 10 == 0 ? 100 : UniformInt(rng, 1, 100);
    const int m = UniformInt(rng, 0, 200);
    const double cond = trial % 3 == 0 ? 1e6 : std::pow(10.0, Uniform(rng, 0.0, 6.0));
    const Problem p = RandomProblem(rng, n, m, cond, trial % 5 == 0);
    DenseQpSolver solver(p.h, m);
    const Solution s = SolveWith(solver, p);
    ASSERT_EQ(s.status, QpStatus::kOptimal) << "problem " << trial << ": n " << n << ", m " << m;
    ExpectConsistentActiveSet(solver, m);
    const Kkt kkt = KktResiduals(p, s.x, s.lambda);
    EXPECT_LE(kkt.Worst(), 1e-9) << "problem " << trial << ": n " << n << ", m " << m
                                 << ", stationarity " << kkt.stationarity << ", feasibility "
                                 << kkt.feasibility << ", multipliers " << kkt.multipliers
                                 << ", complementarity " << kkt.complementarity;
    if (kkt.Worst() > worst_value) {
      worst_value = kkt.Worst();
      worst_problem = trial;
    }
    worst.Accumulate(kkt);
    total_iterations += s.iterations;
    max_active = std::max(max_active, solver.num_active());
  }
  std::printf(
      "worst scaled KKT residuals over %d problems: stationarity %.2e, feasibility %.2e, "
      "multipliers %.2e, complementarity %.2e (worst problem %d); %ld iterations in all, "
      "up to %d active\n",
      kRandomProblems, worst.stationarity, worst.feasibility, worst.multipliers,
      worst.complementarity, worst_problem, total_iterations, max_active);
}

// The reference: every subset of at most n rows, its equality-constrained QP solved through
// the KKT system (singular systems, dependent rows, skipped), kept if primal feasible with
// λ ≥ 0; the least objective wins. None kept: infeasible. The condition number of the
// winner's KKT matrix says how far double precision determines x at all.
struct Enumerated {
  bool feasible = false;
  Eigen::VectorXd x;
  double objective = kInf;
  double condition = 1.0;
};

Enumerated Enumerate(const Problem& p) {
  const int n = static_cast<int>(p.h.rows());
  const int m = static_cast<int>(p.c.rows());
  Enumerated best;
  for (int mask = 0; mask < (1 << m); ++mask) {
    std::vector<int> rows;
    for (int i = 0; i < m; ++i) {
      if (mask & (1 << i)) rows.push_back(i);
    }
    const int k = static_cast<int>(rows.size());
    if (k > n) continue;
    bool absent = false;
    for (int i : rows) absent = absent || p.b[i] == -kInf;
    if (absent) continue;
    // [H −N; Nᵀ 0] [x; λ] = [−g; b_S]
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + k, n + k);
    Eigen::VectorXd rhs(n + k);
    kkt.topLeftCorner(n, n) = p.h;
    rhs.head(n) = -p.g;
    for (int j = 0; j < k; ++j) {
      kkt.block(0, n + j, n, 1) = -p.c.row(rows[j]).transpose();
      kkt.block(n + j, 0, 1, n) = p.c.row(rows[j]);
      rhs[n + j] = p.b[rows[j]];
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    if (lu.rank() < n + k) continue;
    const Eigen::VectorXd solution = lu.solve(rhs);
    const Eigen::VectorXd x = solution.head(n);
    // Accepted to 1e-9 relative: at a degenerate vertex several subsets are optimal, with
    // multipliers and slacks at rounding level.
    if (k > 0 && solution.tail(k).minCoeff() <
                     -1e-9 * std::max(1.0, solution.tail(k).lpNorm<Eigen::Infinity>())) {
      continue;
    }
    bool feasible = true;
    for (int i = 0; i < m && feasible; ++i) {
      if (p.b[i] == -kInf) continue;
      const double scale = std::abs(p.b[i]) + p.c.row(i).lpNorm<1>() * x.lpNorm<Eigen::Infinity>();
      feasible = p.c.row(i).dot(x) - p.b[i] >= -1e-9 * std::max(scale, 1e-300);
    }
    if (!feasible) continue;
    const double objective = Objective(p, x);
    if (objective < best.objective) {
      // Equilibrated first (rows and columns by the root of their largest entry): the size
      // of H against C is no ill-conditioning.
      const Eigen::VectorXd equilibrate =
          kkt.cwiseAbs().rowwise().maxCoeff().cwiseSqrt().cwiseInverse();
      const Eigen::MatrixXd scaled = equilibrate.asDiagonal() * kkt * equilibrate.asDiagonal();
      const Eigen::VectorXd singular = Eigen::JacobiSVD<Eigen::MatrixXd>(scaled).singularValues();
      best = {true, x, objective, singular[0] / singular[n + k - 1]};
    }
  }
  return best;
}

// 2. Small problems against the enumeration of all active sets, feasible ones and ones with
// b drawn at random (often infeasible). Where the optimal KKT matrix has a condition number
// above 1e6, the data fix x only to about 1e6·ε relative: both solutions are then held to
// the KKT conditions instead of to each other.
TEST(DenseQpSolverTest, SmallProblemsMatchEnumerationOfActiveSets) {
  Rng rng(7);
  int infeasible = 0;
  int ill_conditioned = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 600; ++trial) {
    const int n = UniformInt(rng, 1, 4);
    const int m = UniformInt(rng, 0, 8);
    Problem p = RandomProblem(rng, n, m, std::pow(10.0, Uniform(rng, 0.0, 3.0)), trial % 4 == 0);
    if (trial % 3 == 1) {
      for (int i = 0; i < m; ++i) p.b[i] = 2.0 * Gaussian(rng, 1)[0];
    }
    const Enumerated truth = Enumerate(p);
    const Solution s = SolveCold(p);
    if (!truth.feasible) {
      ++infeasible;
      EXPECT_EQ(s.status, QpStatus::kInfeasible) << "problem " << trial;
      continue;
    }
    ASSERT_EQ(s.status, QpStatus::kOptimal) << "problem " << trial;
    if (truth.condition > 1e6) {
      ++ill_conditioned;
      EXPECT_LE(KktResiduals(p, s.x, s.lambda).Worst(), 1e-9) << "problem " << trial;
      continue;
    }
    const double difference = RelativeDifference(s.x, truth.x);
    worst = std::max(worst, difference);
    EXPECT_LE(difference, 1e-9) << "problem " << trial << ": n " << n << ", m " << m;
    EXPECT_NEAR(Objective(p, s.x), truth.objective,
                1e-9 * std::max(1.0, std::abs(truth.objective)));
  }
  std::printf(
      "600 small problems (%d infeasible, %d ill-conditioned): worst relative difference to "
      "enumeration %.2e\n",
      infeasible, ill_conditioned, worst);
  EXPECT_GT(infeasible, 20);  // the infeasible branch is exercised
}

// Dependent rows written out: duplicates, a multiple, a sum, more rows through the optimum
// than variables.
TEST(DenseQpSolverTest, LinearlyDependentRowsMatchEnumeration) {
  Problem p;
  p.h = Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal();
  p.g = Eigen::Vector3d(1.0, 1.0, 1.0);
  p.c.resize(8, 3);
  p.c << 1, 0, 0,  //
      1, 0, 0,     // a duplicate
      2, 0, 0,     // a multiple
      0, 1, 0,     //
      1, 1, 0,     // a sum, through the optimum
      1, 1, 1,     //
      0, 0, 1,     //
      0, 0, 1;     // a duplicate
  p.b.resize(8);
  p.b << 1, 1, 2, 1, 2, 3, 1, 1;
  const Enumerated truth = Enumerate(p);
  ASSERT_TRUE(truth.feasible);
  const Solution s = SolveCold(p);
  ASSERT_EQ(s.status, QpStatus::kOptimal);
  EXPECT_LE(RelativeDifference(s.x, truth.x), 1e-12);
  EXPECT_LE(RelativeDifference(s.x, Eigen::Vector3d(1.0, 1.0, 1.0)), 1e-12);
  EXPECT_LE(KktResiduals(p, s.x, s.lambda).Worst(), 1e-12);

  // An equality as a row and a negative multiple of it: x₁ + 3x₂ = 1.
  Problem equality;
  equality.h = Eigen::Vector2d(1.0, 10.0).asDiagonal();
  equality.g = Eigen::Vector2d(-5.0, -5.0);
  equality.c.resize(3, 2);
  equality.c << 1, 3, -2, -6, -1, -3;
  equality.b.resize(3);
  equality.b << 1, -2, -1;
  const Enumerated equality_truth = Enumerate(equality);
  ASSERT_TRUE(equality_truth.feasible);
  const Solution on_line = SolveCold(equality);
  ASSERT_EQ(on_line.status, QpStatus::kOptimal);
  EXPECT_LE(RelativeDifference(on_line.x, equality_truth.x), 1e-12);
  EXPECT_NEAR(on_line.x[0] + 3.0 * on_line.x[1], 1.0, 1e-12);
  EXPECT_LE(KktResiduals(equality, on_line.x, on_line.lambda).Worst(), 1e-12);

  // x₁ + x₂ ≥ 1 with −x₁ ≥ 0 and −x₂ ≥ 0: the third row is a combination of the others.
  Problem infeasible;
  infeasible.h = Eigen::Matrix2d::Identity();
  infeasible.g = Eigen::Vector2d(-1.0, -1.0);
  infeasible.c.resize(3, 2);
  infeasible.c << -1, 0, 0, -1, 1, 1;
  infeasible.b.resize(3);
  infeasible.b << 0, 0, 1;
  EXPECT_EQ(SolveCold(infeasible).status, QpStatus::kInfeasible);
}

// 3. No row binding: −H⁻¹g to 1e-12.
TEST(DenseQpSolverTest, UnconstrainedSolutionWhenNoRowBinds) {
  Rng rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = UniformInt(rng, 1, 100);
    const int m = UniformInt(rng, 1, 200);
    Problem p = RandomProblem(rng, n, m, std::pow(10.0, Uniform(rng, 0.0, 2.0)), false);
    p.g = Gaussian(rng, n);
    const Eigen::VectorXd expected = p.h.ldlt().solve(-p.g);
    DenseQpSolver solver(p.h, m);
    Eigen::VectorXd x(n);
    // All rows absent.
    ASSERT_EQ(solver.Solve(p.g, p.c, Eigen::VectorXd::Constant(m, -kInf), x), QpStatus::kOptimal);
    EXPECT_LE((x - expected).lpNorm<Eigen::Infinity>(), 1e-12 * expected.lpNorm<Eigen::Infinity>());
    EXPECT_EQ(solver.num_active(), 0);
    EXPECT_EQ(solver.iterations(), 0);
    // All rows far from binding.
    const Eigen::VectorXd far = p.c * expected - Eigen::VectorXd::Constant(m, 1e3);
    ASSERT_EQ(solver.Solve(p.g, p.c, far, x), QpStatus::kOptimal);
    EXPECT_LE((x - expected).lpNorm<Eigen::Infinity>(), 1e-12 * expected.lpNorm<Eigen::Infinity>());
    EXPECT_EQ(solver.num_active(), 0);
    EXPECT_EQ(solver.row_multipliers(), Eigen::VectorXd::Zero(m));
    // No rows at all.
    ASSERT_EQ(solver.Solve(p.g, Eigen::MatrixXd(0, n), Eigen::VectorXd(0), x), QpStatus::kOptimal);
    EXPECT_LE((x - expected).lpNorm<Eigen::Infinity>(), 1e-12 * expected.lpNorm<Eigen::Infinity>());
    ASSERT_EQ(solver.Solve(p.g, Eigen::MatrixXd(0, 0), Eigen::VectorXd(0), x), QpStatus::kOptimal);
    EXPECT_LE((x - expected).lpNorm<Eigen::Infinity>(), 1e-12 * expected.lpNorm<Eigen::Infinity>());
  }
}

// 4. Infeasible, iteration limit, bad input.
TEST(DenseQpSolverTest, InfeasibleProblem) {
  DenseQpSolver solver(Eigen::MatrixXd::Identity(1, 1), 2);
  Eigen::VectorXd x(1);
  const Eigen::VectorXd g = Eigen::VectorXd::Zero(1);
  const Eigen::MatrixXd c = (Eigen::MatrixXd(2, 1) << 1.0, -1.0).finished();  // x ≥ 1, −x ≥ 0
  EXPECT_EQ(solver.Solve(g, c, Eigen::Vector2d(1.0, 0.0), x), QpStatus::kInfeasible);
  EXPECT_TRUE(x.allFinite());
  // The same rows, one absent: feasible.
  EXPECT_EQ(solver.Solve(g, c, Eigen::Vector2d(1.0, -kInf), x), QpStatus::kOptimal);
  EXPECT_DOUBLE_EQ(x[0], 1.0);
  EXPECT_DOUBLE_EQ(solver.row_multipliers()[0], 1.0);
  // b = +∞ can never be met.
  EXPECT_EQ(solver.Solve(g, c, Eigen::Vector2d(kInf, -kInf), x), QpStatus::kInfeasible);
}

TEST(DenseQpSolverTest, ZeroRows) {
  DenseQpSolver solver(Eigen::MatrixXd::Identity(2, 2), 3);
  Eigen::VectorXd x(2);
  const Eigen::VectorXd g = Eigen::Vector2d(1.0, -1.0);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(3, 2);
  c(2, 0) = 1.0;  // x₁ ≥ 0
  EXPECT_EQ(solver.Solve(g, c, Eigen::Vector3d(0.0, -1.0, 0.0), x), QpStatus::kOptimal);
  EXPECT_EQ(x, Eigen::Vector2d(0.0, 1.0));
  EXPECT_EQ(solver.num_active(), 1);
  EXPECT_EQ(solver.active_set()[0], 2);
  EXPECT_EQ(solver.Solve(g, c, Eigen::Vector3d(0.0, 1e-300, 0.0), x), QpStatus::kInfeasible);
}

TEST(DenseQpSolverTest, IterationLimit) {
  const Eigen::MatrixXd h = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::VectorXd g = Eigen::VectorXd::Zero(2);
  const Eigen::MatrixXd c = Eigen::MatrixXd::Identity(2, 2);  // x ≥ (1, 2): two additions
  const Eigen::VectorXd b = Eigen::Vector2d(1.0, 2.0);
  DenseQpSolver limited(h, 2, 1);
  Eigen::VectorXd x(2);
  EXPECT_EQ(limited.Solve(g, c, b, x), QpStatus::kIterationLimit);
  EXPECT_EQ(limited.iterations(), 1);
  EXPECT_EQ(x, Eigen::Vector2d(0.0, 2.0));  // the last iterate: the most violated row met
  EXPECT_EQ(limited.num_active(), 1);
  DenseQpSolver enough(h, 2, 2);
  EXPECT_EQ(enough.Solve(g, c, b, x), QpStatus::kOptimal);
  EXPECT_EQ(x, Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(enough.iterations(), 2);
}

TEST(DenseQpSolverTest, BadInput) {
  DenseQpSolver solver(Eigen::MatrixXd::Identity(3, 3), 2);
  const Eigen::VectorXd g = Eigen::Vector3d(1.0, 2.0, 3.0);
  const Eigen::MatrixXd c = Eigen::MatrixXd::Identity(2, 3);
  const Eigen::VectorXd b = Eigen::Vector2d(-5.0, -5.0);
  Eigen::VectorXd x = Eigen::Vector3d::Constant(7.0);
  Eigen::VectorXd short_x(2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.Solve(Eigen::Vector2d(1.0, 2.0), c, b, x), QpStatus::kBadInput);
  EXPECT_EQ(solver.Solve(g, Eigen::MatrixXd::Identity(2, 2), b, x), QpStatus::kBadInput);
  EXPECT_EQ(solver.Solve(g, Eigen::MatrixXd::Identity(3, 3), Eigen::Vector3d::Zero(), x),
            QpStatus::kBadInput);  // more rows than max_constraints
  EXPECT_EQ(solver.Solve(g, c, Eigen::Vector3d::Zero(), x), QpStatus::kBadInput);
  EXPECT_EQ(solver.Solve(g, c, b, short_x), QpStatus::kBadInput);
  EXPECT_EQ(solver.Solve(Eigen::Vector3d(1.0, nan, 3.0), c, b, x), QpStatus::kBadInput);
  EXPECT_EQ(solver.Solve(g, c, Eigen::Vector2d(nan, 0.0), x), QpStatus::kBadInput);
  Eigen::MatrixXd c_inf = c;
  c_inf(1, 2) = kInf;
  EXPECT_EQ(solver.Solve(g, c_inf, b, x), QpStatus::kBadInput);
  EXPECT_EQ(x, Eigen::Vector3d::Constant(7.0));  // untouched
  EXPECT_EQ(solver.num_active(), 0);
  EXPECT_EQ(solver.Solve(g, c, b, x), QpStatus::kOptimal);
  EXPECT_EQ(x, -g);
}

// 5. Warm start on nearby problems: the same x as a fresh solver, no more iterations.
void CompareWarmAndCold(double perturbation, bool expect_fewer) {
  Rng rng(11);
  const int n = 40;  // 4 MVs × 10 moves
  const int m = 120;
  // Relaxed by twice the largest perturbation first: rows through the drawn point may pin x
  // (a row and its negative), and no perturbation may make the problem infeasible.
  Problem base = RandomProblem(rng, n, m, 1e3, false);
  base.b.array() -= 2.0 * perturbation;
  DenseQpSolver warm(base.h, m);
  long warm_iterations = 0;
  long cold_iterations = 0;
  double worst = 0.0;
  int active = 0;
  for (int k = 0; k < 50; ++k) {
    Problem p = base;
    for (int i = 0; i < m; ++i) {
      if (p.b[i] != -kInf) p.b[i] += Uniform(rng, -perturbation, perturbation);
    }
    const Solution s_warm = SolveWith(warm, p);
    const Solution s_cold = SolveCold(p);
    ASSERT_EQ(s_warm.status, QpStatus::kOptimal) << "problem " << k;
    ASSERT_EQ(s_cold.status, QpStatus::kOptimal) << "problem " << k;
    worst = std::max(worst, RelativeDifference(s_warm.x, s_cold.x));
    EXPECT_LE(RelativeDifference(s_warm.x, s_cold.x), 1e-9) << "problem " << k;
    EXPECT_LE(KktResiduals(p, s_warm.x, s_warm.lambda).Worst(), 1e-9) << "problem " << k;
    warm_iterations += s_warm.iterations;
    cold_iterations += s_cold.iterations;
    active += warm.num_active();
  }
  std::printf(
      "b perturbed by %g: iterations over 50 solves warm %ld, cold %ld (%.1f active on "
      "average); largest difference %.2e\n",
      perturbation, warm_iterations, cold_iterations, active / 50.0, worst);
  if (expect_fewer) {
    EXPECT_LE(warm_iterations, cold_iterations);
  }
  // Cleared, the solver is cold again.
  Problem p = base;
  warm.ClearWarmStart();
  EXPECT_EQ(SolveWith(warm, p).iterations, SolveCold(p).iterations);
}

TEST(DenseQpSolverTest, WarmStartGivesColdSolutionInFewerIterations) {
  CompareWarmAndCold(1e-3, true);
}

TEST(DenseQpSolverTest, WarmStartAfterLargerChangesGivesColdSolution) {
  CompareWarmAndCold(0.3, false);
}

TEST(DenseQpSolverTest, WarmStartSurvivesRowsThatAreGone) {
  Rng rng(5);
  const Problem p = RandomProblem(rng, 20, 60, 10.0, false);
  DenseQpSolver solver(p.h, 60);
  ASSERT_EQ(SolveWith(solver, p).status, QpStatus::kOptimal);
  ASSERT_GT(solver.num_active(), 2);
  // Fewer rows, and some of the active ones absent.
  Problem fewer = p;
  fewer.c = p.c.topRows(30);
  fewer.b = p.b.head(30);
  for (int k = 0; k < solver.num_active(); k += 2) {
    if (solver.active_set()[k] < 30) fewer.b[solver.active_set()[k]] = -kInf;
  }
  const Solution warm = SolveWith(solver, fewer);
  const Solution cold = SolveCold(fewer);
  ASSERT_EQ(warm.status, QpStatus::kOptimal);
  EXPECT_LE(RelativeDifference(warm.x, cold.x), 1e-9);
  EXPECT_LE(KktResiduals(fewer, warm.x, warm.lambda).Worst(), 1e-9);
}

// Rows through one vertex, more than n of them, some nearly parallel (multipliers up to
// 1e7), some equalities written as a row and a negative multiple of it: the vertex is
// optimal, and rounding must not make it look infeasible (the partner of an active row,
// violated by 1e-13, is dependent with no dual step: implied, not infeasible).
TEST(DenseQpSolverTest, DegenerateVertexIsOptimalNotInfeasible) {
  Rng rng(19);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = UniformInt(rng, 2, 8);
    const int m = UniformInt(rng, n + 1, 4 * n);
    Problem p;
    p.h = RandomSpd(rng, n, std::pow(10.0, Uniform(rng, 0.0, 4.0)));
    const Eigen::VectorXd vertex = Gaussian(rng, n);
    p.c.resize(m, n);
    for (int i = 0; i < m; ++i) {
      p.c.row(i) = Gaussian(rng, n).transpose();
      const double kind = Uniform(rng, 0.0, 1.0);
      if (i > 0 && kind < 0.3) {
        p.c.row(i) = p.c.row(i - 1) + 1e-4 * p.c.row(i);  // nearly parallel
      } else if (i > 0 && kind < 0.5) {
        // A negative multiple: with its partner, an equality written as two rows.
        p.c.row(i) = -Uniform(rng, 0.1, 10.0) * p.c.row(UniformInt(rng, 0, i - 1));
      }
    }
    p.b = p.c * vertex;
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m);
    for (int i = 0; i < n / 2 + 1; ++i) lambda[UniformInt(rng, 0, m - 1)] = Uniform(rng, 0.1, 2.0);
    p.g = -p.h * vertex + p.c.transpose() * lambda;
    const Solution s = SolveCold(p);
    ASSERT_EQ(s.status, QpStatus::kOptimal) << "problem " << trial;
    EXPECT_LE(KktResiduals(p, s.x, s.lambda).Worst(), 1e-9) << "problem " << trial;
  }
}

// The QDMC shape: 3 MVs × 10 moves, 2 CVs over 30 samples of first-order step responses;
// limits on the moves, on the inputs (cumulative sums: the first is a multiple of a move
// row) and on the predicted outputs. A run of 40 samples with a drifting error, warm
// against cold.
TEST(DenseQpSolverTest, QdmcShapedSequence) {
  Rng rng(23);
  const int nu = 3, ny = 2, moves = 10, horizon = 30;
  const int n = nu * moves;
  Eigen::MatrixXd gain(ny, nu), tau(ny, nu);
  for (int i = 0; i < ny; ++i) {
    for (int j = 0; j < nu; ++j) {
      gain(i, j) = Uniform(rng, -2.0, 2.0);
      tau(i, j) = Uniform(rng, 1.0, 10.0);
    }
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(horizon * ny, n);  // dynamic matrix
  for (int k = 0; k < horizon; ++k) {
    for (int l = 0; l <= std::min(k, moves - 1); ++l) {
      for (int i = 0; i < ny; ++i) {
        for (int j = 0; j < nu; ++j) {
          a(k * ny + i, l * nu + j) = gain(i, j) * (1.0 - std::exp(-(k - l + 1) / tau(i, j)));
        }
      }
    }
  }
  Problem p;
  p.h = a.transpose() * a + 0.01 * Eigen::MatrixXd::Identity(n, n);
  p.h = 0.5 * (p.h + p.h.transpose()).eval();
  Eigen::MatrixXd cumulative = Eigen::MatrixXd::Zero(n, n);  // u_k − u_prev = Σ_{l ≤ k} Δu_l
  for (int k = 0; k < moves; ++k) {
    for (int l = 0; l <= k; ++l) cumulative.block(k * nu, l * nu, nu, nu).setIdentity();
  }
  const int m = 4 * n + 2 * horizon * ny;
  p.c.resize(m, n);
  p.c << Eigen::MatrixXd::Identity(n, n), -Eigen::MatrixXd::Identity(n, n), cumulative, -cumulative,
      a, -a;
  DenseQpSolver warm(p.h, m);
  Eigen::VectorXd u_prev = Eigen::VectorXd::Zero(nu);
  Eigen::VectorXd error = 3.0 * Gaussian(rng, horizon * ny);
  long warm_iterations = 0, cold_iterations = 0;
  int most_active = 0;
  for (int sample = 0; sample < 40; ++sample) {
    error = 0.9 * error + 0.3 * Gaussian(rng, horizon * ny);
    p.g = -a.transpose() * error;
    p.b.resize(m);
    const double move_limit = 0.3, u_limit = 1.0, y_limit = 2.0;
    p.b.segment(0, 2 * n).setConstant(-move_limit);
    for (int k = 0; k < moves; ++k) {
      p.b.segment(2 * n + k * nu, nu) = -Eigen::VectorXd::Constant(nu, u_limit) - u_prev;
      p.b.segment(3 * n + k * nu, nu) = -Eigen::VectorXd::Constant(nu, u_limit) + u_prev;
    }
    // −y_limit ≤ A ΔU − error ≤ y_limit, where the error is the free response's offset.
    p.b.segment(4 * n, horizon * ny) = error - Eigen::VectorXd::Constant(horizon * ny, y_limit);
    p.b.segment(4 * n + horizon * ny, horizon * ny) =
        -error - Eigen::VectorXd::Constant(horizon * ny, y_limit);
    // Output limits soft in effect: the ones no input can meet are left out this sample.
    const Solution s_cold = SolveCold(p);
    if (s_cold.status == QpStatus::kInfeasible) {
      p.b.tail(2 * horizon * ny).setConstant(-kInf);
    }
    const Solution s_warm = SolveWith(warm, p);
    const Solution s_check = SolveCold(p);
    ASSERT_EQ(s_warm.status, QpStatus::kOptimal) << "sample " << sample;
    ASSERT_EQ(s_check.status, QpStatus::kOptimal) << "sample " << sample;
    EXPECT_LE(RelativeDifference(s_warm.x, s_check.x), 1e-9) << "sample " << sample;
    EXPECT_LE(KktResiduals(p, s_warm.x, s_warm.lambda).Worst(), 1e-9) << "sample " << sample;
    warm_iterations += s_warm.iterations;
    cold_iterations += s_check.iterations;
    most_active = std::max(most_active, warm.num_active());
    u_prev += s_warm.x.head(nu);
  }
  std::printf("QDMC-shaped run, 40 samples: iterations warm %ld, cold %ld, up to %d active\n",
              warm_iterations, cold_iterations, most_active);
  EXPECT_GT(most_active, 0);
}

// 6. No allocation in Solve (warm, cold, infeasible, bad input) after one warm-up call.
TEST(DenseQpSolverTest, SolveDoesNotAllocate) {
  if (!testing::MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  Rng rng(13);
  const Problem p = RandomProblem(rng, 100, 200, 1e4, false);
  Problem infeasible = p;
  infeasible.c.row(0).setZero();
  infeasible.b[0] = 1.0;
  DenseQpSolver solver(p.h, 200);
  Eigen::VectorXd x(100);
  ASSERT_EQ(solver.Solve(p.g, p.c, p.b, x), QpStatus::kOptimal);
  QpStatus statuses[5];
  testing::MallocCounter counter;
  statuses[0] = solver.Solve(p.g, p.c, p.b, x);
  solver.ClearWarmStart();
  statuses[1] = solver.Solve(p.g, p.c, p.b, x);
  statuses[2] = solver.Solve(infeasible.g, infeasible.c, infeasible.b, x);
  statuses[3] = solver.Solve(p.g.head(99), p.c, p.b, x);
  statuses[4] = solver.Solve(p.g, p.c.topRows(50), p.b.head(50), x);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(statuses[0], QpStatus::kOptimal);
  EXPECT_EQ(statuses[1], QpStatus::kOptimal);
  EXPECT_EQ(statuses[2], QpStatus::kInfeasible);
  EXPECT_EQ(statuses[3], QpStatus::kBadInput);
  EXPECT_EQ(statuses[4], QpStatus::kOptimal);
}

// 7. The constructor's checks.
TEST(DenseQpSolverTest, ConstructorRejectsBadHessians) {
  EXPECT_THROW(DenseQpSolver(Eigen::MatrixXd(0, 0), 1), std::invalid_argument);
  EXPECT_THROW(DenseQpSolver(Eigen::MatrixXd::Identity(2, 3), 1), std::invalid_argument);
  EXPECT_THROW(DenseQpSolver((Eigen::MatrixXd(2, 2) << 2, 1, 0, 2).finished(), 1),
               std::invalid_argument);  // not symmetric
  EXPECT_THROW(DenseQpSolver((Eigen::MatrixXd(2, 2) << 1, 2, 2, 1).finished(), 1),
               std::invalid_argument);  // indefinite
  EXPECT_THROW(DenseQpSolver((Eigen::MatrixXd(2, 2) << 1, 1, 1, 1).finished(), 1),
               std::invalid_argument);  // singular
  EXPECT_THROW(DenseQpSolver(-Eigen::MatrixXd::Identity(2, 2), 1), std::invalid_argument);
  EXPECT_THROW(DenseQpSolver(Eigen::MatrixXd::Zero(2, 2), 1), std::invalid_argument);
  Eigen::MatrixXd h = Eigen::MatrixXd::Identity(2, 2);
  h(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(DenseQpSolver(h, 1), std::invalid_argument);
  h(1, 1) = kInf;
  EXPECT_THROW(DenseQpSolver(h, 1), std::invalid_argument);
  EXPECT_THROW(DenseQpSolver(Eigen::MatrixXd::Identity(2, 2), -1), std::invalid_argument);
  EXPECT_THROW(DenseQpSolver(Eigen::MatrixXd::Identity(2, 2), 1, -1), std::invalid_argument);
  // Symmetric to rounding is accepted.
  h = Eigen::MatrixXd::Identity(2, 2);
  h(0, 1) = 0.5;
  h(1, 0) = 0.5 + 1e-14;
  EXPECT_NO_THROW(DenseQpSolver(h, 1));
  const DenseQpSolver solver(Eigen::MatrixXd::Identity(3, 3), 7);
  EXPECT_EQ(solver.num_variables(), 3);
  EXPECT_EQ(solver.max_constraints(), 7);
}

// The QDMC size, timed (printed, not asserted: the machine is shared).
TEST(DenseQpSolverTest, TimingOfTheQdmcSize) {
  Rng rng(17);
  const Problem p = RandomProblem(rng, 100, 200, 1e4, false);
  DenseQpSolver solver(p.h, 200);
  Eigen::VectorXd x(100);
  ASSERT_EQ(solver.Solve(p.g, p.c, p.b, x), QpStatus::kOptimal);
  const int cold_iterations = solver.iterations();
  const int repeats = kTimedSolves;
  using Clock = std::chrono::steady_clock;
  auto start = Clock::now();
  for (int k = 0; k < repeats; ++k) {
    solver.ClearWarmStart();
    ASSERT_EQ(solver.Solve(p.g, p.c, p.b, x), QpStatus::kOptimal);
  }
  const double cold = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
  start = Clock::now();
  for (int k = 0; k < repeats; ++k) ASSERT_EQ(solver.Solve(p.g, p.c, p.b, x), QpStatus::kOptimal);
  const double warm = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
  std::printf(
      "n 100, m 200, %d active: cold %.1f µs (%d iterations), warm %.1f µs (%d iterations) "
      "per solve\n",
      solver.num_active(), cold / repeats, cold_iterations, warm / repeats, solver.iterations());
}

}  // namespace
}  // namespace neurodmc::controller
