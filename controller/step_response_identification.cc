#include "controller/step_response_identification.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace neurodmc::controller {

namespace {

// A regressor variable: column `index` of the MVs or of the disturbances.
struct Variable {
  bool disturbance;
  int index;
  std::string Name() const { return (disturbance ? "d" : "u") + std::to_string(index + 1); }
};

// A disturbance that stays within rounding of its first value gives no column to fit.
bool Moved(const Eigen::Ref<const Eigen::VectorXd>& values) {
  const double range = values.maxCoeff() - values.minCoeff();
  return range > 1e-9 * std::max(1.0, values.cwiseAbs().maxCoeff());
}

// Second differences of every variable's S_1..S_N (S_0 = 0), the constant left free.
Eigen::MatrixXd CurvaturePenalty(int variables, int horizon, int parameters) {
  Eigen::MatrixXd penalty = Eigen::MatrixXd::Zero(variables * (horizon - 1), parameters);
  for (int c = 0; c < variables; ++c) {
    for (int i = 1; i < horizon; ++i) {  // S_{i+1} − 2 S_i + S_{i−1}
      const int row = c * (horizon - 1) + i - 1;
      penalty(row, c * horizon + i) = 1.0;
      penalty(row, c * horizon + i - 1) = -2.0;
      if (i > 1) penalty(row, c * horizon + i - 2) = 1.0;
    }
  }
  return penalty;
}

struct RegularizedFit {
  Eigen::MatrixXd solution;  // parameters × outputs
  double hat_trace = 0.0;    // tr H: the effective number of fitted parameters
  Eigen::VectorXd variance_factor;  // diag(M⁻¹AᵀAM⁻¹), M = AᵀA + λLᵀL: σ² times it is var θ
};

// min ‖Y − Aθ‖² + λ‖Lθ‖² by QR of [A; √λ L] (columns scaled by `norms`; full rank).
RegularizedFit SolveRegularized(const Eigen::MatrixXd& a, const Eigen::MatrixXd& y,
                                const Eigen::MatrixXd& penalty, double lambda,
                                const Eigen::VectorXd& norms, bool with_variance) {
  const auto m = a.rows();
  const auto p = a.cols();
  const auto r = lambda > 0.0 ? penalty.rows() : 0;
  Eigen::MatrixXd augmented(m + r, p);
  augmented.topRows(m) = a;
  if (r > 0) augmented.bottomRows(r) = std::sqrt(lambda) * penalty;
  augmented = augmented * norms.cwiseInverse().asDiagonal();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(augmented);
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(m + r, p);
  const auto upper = qr.matrixQR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  RegularizedFit fit;
  fit.solution = norms.cwiseInverse().asDiagonal() *
                 Eigen::MatrixXd(upper.solve(q.topRows(m).transpose() * y));
  fit.hat_trace = q.topRows(m).squaredNorm();
  if (with_variance) {
    // M⁻¹Aᵀ = R⁻¹Q₁ᵀ in the scaled coordinates.
    const Eigen::MatrixXd spread = upper.solve(Eigen::MatrixXd(q.topRows(m).transpose()));
    fit.variance_factor = spread.rowwise().squaredNorm().cwiseQuotient(norms.cwiseAbs2());
  }
  return fit;
}

}  // namespace

IdentificationResult IdentifyStepResponse(const StepTestRecord& record,
                                          const IdentificationSettings& settings) {
  const int horizon = settings.horizon;
  const auto samples = record.outputs.rows();
  const int ny = static_cast<int>(record.outputs.cols());
  const int nu = static_cast<int>(record.inputs.cols());
  const int nd = static_cast<int>(record.disturbances.cols());
  if (horizon < 1) {
    throw std::invalid_argument("identification: horizon must be ≥ 1, got " +
                                std::to_string(horizon));
  }
  if (!(record.sample_time > 0.0)) {
    throw std::invalid_argument("identification: sample time must be > 0, got " +
                                std::to_string(record.sample_time));
  }
  if (ny == 0 || nu == 0) throw std::invalid_argument("identification: no outputs or no MVs");
  if (record.inputs.rows() != samples || (nd > 0 && record.disturbances.rows() != samples)) {
    throw std::invalid_argument("identification: " + std::to_string(samples) + " outputs but " +
                                std::to_string(record.inputs.rows()) + " MV and " +
                                std::to_string(record.disturbances.rows()) +
                                " disturbance samples");
  }
  if (!record.outputs.allFinite() || !record.inputs.allFinite() ||
      !record.disturbances.allFinite()) {
    throw std::invalid_argument("identification: the record holds a non-finite value");
  }

  IdentificationResult result;
  std::vector<Variable> variables;
  for (int j = 0; j < nu; ++j) variables.push_back({false, j});
  result.disturbance_regressed.assign(static_cast<std::size_t>(nd), false);
  for (int i = 0; i < nd; ++i) {
    const bool moved = Moved(record.disturbances.col(i));
    result.disturbance_regressed[static_cast<std::size_t>(i)] = moved;
    if (moved) {
      variables.push_back({true, i});
    } else if (settings.identify_disturbances) {
      throw std::invalid_argument(
          "identification: disturbance d" + std::to_string(i + 1) +
          " never moved during the test, so its step response cannot be identified (let the "
          "plant move it, e.g. neurodmc-plant --pattern training, or leave its columns out)");
    }
  }

  const int nv = static_cast<int>(variables.size());
  const int parameters = horizon * nv + 1;
  const int rows = static_cast<int>(samples) - horizon;
  if (rows <= parameters) {
    throw std::invalid_argument(
        "identification: " + std::to_string(samples) + " samples leave " +
        std::to_string(std::max(rows, 0)) + " to fit (each needs " + std::to_string(horizon) +
        " of history) for " + std::to_string(parameters) +
        " coefficients per output: record longer (more repeats, a longer hold or settle)");
  }

  // The regressors of row r (sample k = N + r): the last N − 1 moves of every variable,
  // its level N samples back (relative to its first value, which keeps the columns small
  // next to the constant), and the constant.
  Eigen::MatrixXd regressors(rows, parameters);
  for (int c = 0; c < nv; ++c) {
    const Eigen::MatrixXd& source = variables[c].disturbance ? record.disturbances : record.inputs;
    const auto v = source.col(variables[c].index);
    for (int r = 0; r < rows; ++r) {
      const int k = horizon + r;
      for (int i = 1; i < horizon; ++i)
        regressors(r, c * horizon + i - 1) = v(k - i) - v(k - i - 1);
      regressors(r, c * horizon + horizon - 1) = v(k - horizon) - v(0);
    }
  }
  regressors.col(parameters - 1).setOnes();
  const Eigen::MatrixXd targets = record.outputs.bottomRows(rows);

  // Unit-norm columns make the rank decision independent of the signals' units.
  const Eigen::VectorXd norms = regressors.colwise().norm().transpose();
  for (int p = 0; p < parameters; ++p) {
    if (norms(p) == 0.0) {
      const Variable& v = variables[static_cast<std::size_t>(p / horizon)];
      throw std::invalid_argument(
          "identification: " + v.Name() + " did not move at lag " +
          std::to_string(p % horizon + 1) + " within the fitted samples, so S_" +
          std::to_string(p % horizon + 1) +
          " is not determined: step every MV, and settle or hold for at least the horizon");
    }
  }
  const Eigen::MatrixXd scaled = regressors * norms.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> rank_check(scaled);
  rank_check.setThreshold(1e-10);
  if (rank_check.rank() < parameters) {
    throw std::invalid_argument(
        "identification: the record determines only " + std::to_string(rank_check.rank()) + " of " +
        std::to_string(parameters) +
        " coefficients per output: hold each step for at "
        "least the horizon, add repeats, or (for a disturbance) record while it moves more");
  }

  // Smoothing: the penalty on the curvature of every step response, scaled so that a
  // relative weight of 1 balances it against the data. Chosen per output by generalised
  // cross-validation over a grid that includes 0 (plain least squares), unless fixed.
  const Eigen::MatrixXd penalty = CurvaturePenalty(nv, horizon, parameters);
  const double balance = regressors.squaredNorm() / penalty.squaredNorm();
  std::vector<double> grid;
  if (settings.smoothing < 0.0) {
    grid = {0.0, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1.0};
  } else {
    grid = {settings.smoothing};
  }
  std::vector<RegularizedFit> fits;
  for (double weight : grid) {
    fits.push_back(SolveRegularized(regressors, targets, penalty, weight * balance, norms, false));
  }
  Eigen::MatrixXd solution(parameters, ny);
  result.smoothing.resize(ny);
  result.noise_sigma.resize(ny);
  result.residual_rms.resize(ny);
  Eigen::MatrixXd variance_factor(parameters, ny);
  std::map<std::size_t, RegularizedFit> with_variance;
  for (int o = 0; o < ny; ++o) {
    std::size_t best = 0;
    double best_score = 0.0;
    for (std::size_t g = 0; g < grid.size(); ++g) {
      const double rss = (targets.col(o) - regressors * fits[g].solution.col(o)).squaredNorm();
      const double dof = rows - fits[g].hat_trace;
      const double score = rows * rss / (dof * dof);  // GCV
      if (g == 0 || score < best_score) {
        best = g;
        best_score = score;
      }
    }
    if (with_variance.count(best) == 0) {  // one more solve per distinct weight, not per output
      with_variance[best] =
          SolveRegularized(regressors, targets, penalty, grid[best] * balance, norms, true);
    }
    const RegularizedFit& chosen = with_variance[best];
    solution.col(o) = chosen.solution.col(o);
    variance_factor.col(o) = chosen.variance_factor;
    const double rss = (targets.col(o) - regressors * solution.col(o)).squaredNorm();
    result.smoothing(o) = grid[best];
    result.residual_rms(o) = std::sqrt(rss / rows);
    result.noise_sigma(o) = std::sqrt(rss / (rows - chosen.hat_trace));
  }

  result.rows = rows;
  result.parameters = parameters;
  result.rest_output = solution.row(parameters - 1).transpose();

  StepResponseModel& model = result.model;
  model.sample_time = record.sample_time;
  model.horizon = horizon;
  model.input_steps = Eigen::MatrixXd::Zero(horizon * ny, nu);
  model.disturbance_steps = Eigen::MatrixXd::Zero(horizon * ny, nd);
  result.standard_error = Eigen::MatrixXd::Zero(horizon * ny, nu + nd);
  for (int c = 0; c < nv; ++c) {
    const Variable& v = variables[static_cast<std::size_t>(c)];
    if (v.disturbance && !settings.identify_disturbances) continue;
    Eigen::MatrixXd& steps = v.disturbance ? model.disturbance_steps : model.input_steps;
    const int column = v.disturbance ? nu + v.index : v.index;
    for (int i = 1; i <= horizon; ++i) {
      const int p = c * horizon + i - 1;
      for (int o = 0; o < ny; ++o) {
        steps((i - 1) * ny + o, v.index) = solution(p, o);
        result.standard_error((i - 1) * ny + o, column) =
            result.noise_sigma(o) * std::sqrt(variance_factor(p, o));
      }
    }
  }
  model.Validate();
  return result;
}

}  // namespace neurodmc::controller
