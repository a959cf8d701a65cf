#include "plant/williams_otto.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace neurodmc::plant {
namespace {

constexpr double kSecondsPerHour = 3600.0;

// Everything Eqs. 19-27 need that does not depend on the state.
struct Coefficients {
  double k1;            // Eq. 25, 1/s
  double k2;            // Eq. 26, 1/s
  double k3;            // Eq. 27, 1/s (T_r, not T_c: NOTES.md)
  double feed_a_rate;   // F_a/ρV, 1/s
  double feed_b_rate;   // F_b/ρV, 1/s
  double outflow_rate;  // F_r/ρV with F_r = F_a + F_b, 1/s
};

Coefficients ComputeCoefficients(const WilliamsOttoParameters& p, double feed_a, double feed_b,
                                 double temperature) {
  const double mass = p.density * p.volume;  // ρV, kg
  Coefficients c;
  // The pre-exponential factors are per hour (NOTES.md); time here is in seconds.
  c.k1 = p.k1_per_hour / kSecondsPerHour * std::exp(-p.e1 / temperature);
  c.k2 = p.k2_per_hour / kSecondsPerHour * std::exp(-p.e2 / temperature);
  c.k3 = p.k3_per_hour / kSecondsPerHour * std::exp(-p.e3 / temperature);
  c.feed_a_rate = feed_a / mass;
  c.feed_b_rate = feed_b / mass;
  c.outflow_rate = (feed_a + feed_b) / mass;
  return c;
}

void CheckSteadyStateArguments(const WilliamsOttoParameters& p, double feed_a, double feed_b,
                               double temperature) {
  const auto describe = [&] {
    return "F_a = " + std::to_string(feed_a) + " kg/s, F_b = " + std::to_string(feed_b) +
           " kg/s, T_r = " + std::to_string(temperature) + " °R";
  };
  if (!std::isfinite(feed_a) || !std::isfinite(feed_b) || !std::isfinite(temperature)) {
    throw std::invalid_argument("Williams-Otto steady state: non-finite input: " + describe());
  }
  if (feed_a < 0.0 || feed_b < 0.0 || !(feed_a + feed_b > 0.0)) {
    throw std::invalid_argument(
        "Williams-Otto steady state: feeds must be >= 0 with a positive total: " + describe());
  }
  if (!(temperature > 0.0)) {
    throw std::invalid_argument("Williams-Otto steady state: T_r must be > 0: " + describe());
  }
  if (!(p.density > 0.0) || !(p.volume > 0.0) || !std::isfinite(p.density) ||
      !std::isfinite(p.volume)) {
    throw std::invalid_argument("Williams-Otto steady state: ρ and V must be > 0: ρ = " +
                                std::to_string(p.density) + ", V = " + std::to_string(p.volume));
  }
}

// Converged: the Newton step is at rounding level and the residual is far below the
// dilution rate F_r/ρV (the slowest physical rate scale of the balances).
constexpr double kStepTolerance = 1e-12;
constexpr double kResidualTolerance = 1e-12;

bool IsPhysical(const WilliamsOttoState& x) {
  return x.allFinite() && x.minCoeff() >= -1e-12 && std::abs(x.sum() - 1.0) < 1e-9;
}

// Plain Newton: quadratic from a good guess, such as Table 1 near the operating point.
bool Newton(const WilliamsOttoParameters& p, double feed_a, double feed_b, double temperature,
            double rate_scale, WilliamsOttoState& x) {
  constexpr int kMaxIterations = 50;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const WilliamsOttoState f = WilliamsOttoRhs(p, feed_a, feed_b, temperature, x);
    const WilliamsOttoJacobianMatrix jacobian =
        WilliamsOttoJacobian(p, feed_a, feed_b, temperature, x);
    const WilliamsOttoState step = jacobian.fullPivLu().solve(-f);
    if (!step.allFinite()) return false;
    x += step;
    if (step.lpNorm<Eigen::Infinity>() <= kStepTolerance) {
      const WilliamsOttoState residual = WilliamsOttoRhs(p, feed_a, feed_b, temperature, x);
      return residual.lpNorm<Eigen::Infinity>() <= kResidualTolerance * rate_scale;
    }
  }
  return false;
}

// Pseudo-transient continuation: backward-Euler steps of growing length (switched
// evolution relaxation). They follow the reactor's own transient, which keeps the mass
// fractions non-negative, so a step that leaves the simplex is too long: it is retried
// shorter. As the steps grow they become Newton steps, converging quadratically.
bool PseudoTransient(const WilliamsOttoParameters& p, double feed_a, double feed_b,
                     double temperature, double rate_scale, WilliamsOttoState& x) {
  constexpr int kMaxIterations = 5000;
  constexpr double kMinDt = 1e-12;           // s: far below any reaction time scale here
  constexpr double kNegativeSlack = -1e-13;  // rounding of components that are ~0
  double dt = 0.1 / rate_scale;              // a tenth of the residence time ρV/F_r
  double previous_norm = WilliamsOttoRhs(p, feed_a, feed_b, temperature, x).norm();
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const WilliamsOttoState f = WilliamsOttoRhs(p, feed_a, feed_b, temperature, x);
    const WilliamsOttoJacobianMatrix matrix =
        WilliamsOttoJacobianMatrix::Identity() / dt -
        WilliamsOttoJacobian(p, feed_a, feed_b, temperature, x);
    const WilliamsOttoState step = matrix.fullPivLu().solve(f);
    const WilliamsOttoState candidate = x + step;
    if (!candidate.allFinite() || candidate.minCoeff() < kNegativeSlack) {
      dt *= 0.25;
      if (dt < kMinDt) return false;
      continue;
    }
    x = candidate;
    const double norm = WilliamsOttoRhs(p, feed_a, feed_b, temperature, x).norm();
    if (step.lpNorm<Eigen::Infinity>() <= kStepTolerance &&
        norm <= kResidualTolerance * rate_scale) {
      return true;
    }
    if (norm > 0.0 && previous_norm > 0.0) {
      dt = std::min(dt * std::clamp(previous_norm / norm, 1.2, 10.0), 1e15 / rate_scale);
    }
    previous_norm = norm;
  }
  return false;
}

}  // namespace

WilliamsOttoState WilliamsOttoRhs(const WilliamsOttoParameters& p, double feed_a, double feed_b,
                                  double temperature, const WilliamsOttoState& x) {
  const Coefficients c = ComputeCoefficients(p, feed_a, feed_b, temperature);
  const double r1 = c.k1 * x[kXa] * x[kXb];  // A + B -> C (Eq. 16)
  const double r2 = c.k2 * x[kXb] * x[kXc];  // C + B -> P + E (Eq. 17)
  const double r3 = c.k3 * x[kXc] * x[kXp];  // P + C -> G (Eq. 18)
  WilliamsOttoState dx;
  dx[kXa] = c.feed_a_rate - r1 - x[kXa] * c.outflow_rate;        // Eq. 19
  dx[kXb] = c.feed_b_rate - r1 - r2 - x[kXb] * c.outflow_rate;   // Eq. 20
  dx[kXc] = 2.0 * r1 - 2.0 * r2 - r3 - x[kXc] * c.outflow_rate;  // Eq. 21
  dx[kXe] = 2.0 * r2 - x[kXe] * c.outflow_rate;                  // Eq. 22 (F_r)
  dx[kXg] = 1.5 * r3 - x[kXg] * c.outflow_rate;                  // Eq. 23
  dx[kXp] = r2 - 0.5 * r3 - x[kXp] * c.outflow_rate;             // Eq. 24
  return dx;
}

WilliamsOttoJacobianMatrix WilliamsOttoJacobian(const WilliamsOttoParameters& p, double feed_a,
                                                double feed_b, double temperature,
                                                const WilliamsOttoState& x) {
  const Coefficients c = ComputeCoefficients(p, feed_a, feed_b, temperature);
  const double xa = x[kXa], xb = x[kXb], xc = x[kXc], xp = x[kXp];
  const double out = c.outflow_rate;
  WilliamsOttoJacobianMatrix j = WilliamsOttoJacobianMatrix::Zero();
  // Eq. 19
  j(kXa, kXa) = -c.k1 * xb - out;
  j(kXa, kXb) = -c.k1 * xa;
  // Eq. 20
  j(kXb, kXa) = -c.k1 * xb;
  j(kXb, kXb) = -c.k1 * xa - c.k2 * xc - out;
  j(kXb, kXc) = -c.k2 * xb;
  // Eq. 21
  j(kXc, kXa) = 2.0 * c.k1 * xb;
  j(kXc, kXb) = 2.0 * c.k1 * xa - 2.0 * c.k2 * xc;
  j(kXc, kXc) = -2.0 * c.k2 * xb - c.k3 * xp - out;
  j(kXc, kXp) = -c.k3 * xc;
  // Eq. 22
  j(kXe, kXb) = 2.0 * c.k2 * xc;
  j(kXe, kXc) = 2.0 * c.k2 * xb;
  j(kXe, kXe) = -out;
  // Eq. 23
  j(kXg, kXc) = 1.5 * c.k3 * xp;
  j(kXg, kXg) = -out;
  j(kXg, kXp) = 1.5 * c.k3 * xc;
  // Eq. 24
  j(kXp, kXb) = c.k2 * xc;
  j(kXp, kXc) = c.k2 * xb - 0.5 * c.k3 * xp;
  j(kXp, kXp) = -0.5 * c.k3 * xc - out;
  return j;
}

WilliamsOttoState SolveWilliamsOttoSteadyState(const WilliamsOttoParameters& p, double feed_a,
                                               double feed_b, double temperature) {
  CheckSteadyStateArguments(p, feed_a, feed_b, temperature);
  const double rate_scale = (feed_a + feed_b) / (p.density * p.volume);  // F_r/ρV, 1/s

  // Table 1, the steady state at the paper's operating point.
  WilliamsOttoState x;
  x << 0.1603, 0.5684, 0.0353, 0.1501, 0.0163, 0.0696;
  if (Newton(p, feed_a, feed_b, temperature, rate_scale, x) && IsPhysical(x)) return x;

  // Far from Table 1: start from a reactor full of feed and follow its transient.
  x.setZero();
  x[kXa] = feed_a / (feed_a + feed_b);
  x[kXb] = feed_b / (feed_a + feed_b);
  if (PseudoTransient(p, feed_a, feed_b, temperature, rate_scale, x) && IsPhysical(x)) return x;

  throw std::runtime_error(
      "Williams-Otto steady state: Newton's method did not converge at F_a = " +
      std::to_string(feed_a) + " kg/s, F_b = " + std::to_string(feed_b) +
      " kg/s, T_r = " + std::to_string(temperature) + " °R");
}

}  // namespace neurodmc::plant
