#pragma once

#include <Eigen/Core>

namespace neurodmc::plant {

/// The Williams-Otto CSTR of Eqs. 16-27 with the typos of NOTES.md fixed
/// (x_e F_r/ρV in Eq. 22, T_r in Eq. 27, pre-exponential factors per hour).
/// The state is the mass fractions (x_a, x_b, x_c, x_e, x_g, x_p); time is in seconds.
struct WilliamsOttoParameters {
  double density = 800.9;  ///< ρ, kg/m³ (Table 1)
  double volume = 2.63;    ///< V, m³ (Table 1)
  /// Pre-exponential factors of Eqs. 25-27, per hour.
  double k1_per_hour = 5.9755e9;
  double k2_per_hour = 2.5962e12;
  double k3_per_hour = 9.6283e15;
  /// Activation temperatures of Eqs. 25-27, °R.
  double e1 = 12000.0;
  double e2 = 15000.0;
  double e3 = 20000.0;
};

/// The operating point the deviation variables are taken around (Table 1).
struct WilliamsOttoOperatingPoint {
  double feed_a = 3.4;         ///< F_a, kg/s (MV 1)
  double temperature = 621.0;  ///< T_r, °R (MV 2)
  double feed_b = 9.76;        ///< F_b, kg/s (the disturbance)
};

inline constexpr int kWilliamsOttoStates = 6;
using WilliamsOttoState = Eigen::Matrix<double, kWilliamsOttoStates, 1>;
enum WilliamsOttoSpecies { kXa = 0, kXb, kXc, kXe, kXg, kXp };

using WilliamsOttoJacobianMatrix = Eigen::Matrix<double, kWilliamsOttoStates, kWilliamsOttoStates>;

/// Eqs. 19-24: dx/dt in 1/s for feeds in kg/s and T_r in °R.
/// Real-time safe: allocates nothing and does not throw.
WilliamsOttoState WilliamsOttoRhs(const WilliamsOttoParameters& p, double feed_a, double feed_b,
                                  double temperature, const WilliamsOttoState& x);

/// The analytic Jacobian ∂(dx/dt)/∂x of Eqs. 19-24, in 1/s, at fixed inputs.
/// Real-time safe: allocates nothing and does not throw.
WilliamsOttoJacobianMatrix WilliamsOttoJacobian(const WilliamsOttoParameters& p, double feed_a,
                                                double feed_b, double temperature,
                                                const WilliamsOttoState& x);

/// The steady state of Eqs. 19-24 at the given inputs, by Newton's method on the
/// right-hand side (from Table 1; if that fails, pseudo-transient continuation from
/// the feed composition, which follows the reactor's own transient).
/// @throws std::invalid_argument on non-finite inputs, a negative feed, a total feed
/// F_a + F_b ≤ 0, T_r ≤ 0, or ρ, V ≤ 0.
/// @throws std::runtime_error when it does not converge to a physical steady state.
WilliamsOttoState SolveWilliamsOttoSteadyState(const WilliamsOttoParameters& p, double feed_a,
                                               double feed_b, double temperature);

}  // namespace neurodmc::plant
