#include "controller/step_response_identification.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/QR>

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
                                std::to_string(record.disturbances.rows()) + " disturbance samples");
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
      for (int i = 1; i < horizon; ++i) regressors(r, c * horizon + i - 1) = v(k - i) - v(k - i - 1);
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
          std::to_string(p % horizon + 1) +
          " within the fitted samples, so S_" + std::to_string(p % horizon + 1) +
          " is not determined: step every MV, and settle or hold for at least the horizon");
    }
  }
  const Eigen::MatrixXd scaled = regressors * norms.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(scaled);
  qr.setThreshold(1e-10);
  if (qr.rank() < parameters) {
    throw std::invalid_argument(
        "identification: the record determines only " + std::to_string(qr.rank()) + " of " +
        std::to_string(parameters) + " coefficients per output: hold each step for at least "
        "the horizon, add repeats, or (for a disturbance) record while it moves more");
  }
  const Eigen::MatrixXd solution = norms.cwiseInverse().asDiagonal() * qr.solve(targets);
  const Eigen::MatrixXd residuals = targets - regressors * solution;

  result.rows = rows;
  result.parameters = parameters;
  result.rest_output = solution.row(parameters - 1).transpose();
  result.residual_rms = (residuals.colwise().squaredNorm() / rows).cwiseSqrt().transpose();

  // diag((AᵀA)⁻¹) from A·D⁻¹·P = Q·R: the squared row norms of D⁻¹·P·R⁻¹.
  const Eigen::MatrixXd r_inverse =
      qr.matrixR().topLeftCorner(parameters, parameters).triangularView<Eigen::Upper>().solve(
          Eigen::MatrixXd::Identity(parameters, parameters));
  const Eigen::MatrixXd permuted = qr.colsPermutation() * r_inverse;
  const Eigen::VectorXd unscaled_variance =
      permuted.rowwise().squaredNorm().cwiseQuotient(norms.cwiseAbs2());
  const Eigen::VectorXd noise_variance =
      residuals.colwise().squaredNorm().transpose() / static_cast<double>(rows - parameters);

  result.noise_sigma = noise_variance.cwiseSqrt();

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
            std::sqrt(noise_variance(o) * unscaled_variance(p));
      }
    }
  }
  model.Validate();
  return result;
}

}  // namespace neurodmc::controller
