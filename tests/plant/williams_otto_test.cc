#include "plant/williams_otto.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace neurodmc::plant {
namespace {

constexpr double kFeedA = 3.4;        // kg/s (Table 1)
constexpr double kFeedB = 9.76;       // kg/s (Table 1)
constexpr double kTemperature = 621;  // °R (Table 1)

WilliamsOttoState Table1() {
  WilliamsOttoState x;
  x << 0.1603, 0.5684, 0.0353, 0.1501, 0.0163, 0.0696;
  return x;
}

TEST(WilliamsOttoTest, SteadyStateMatchesTable1) {
  const WilliamsOttoParameters p;
  const WilliamsOttoState x = SolveWilliamsOttoSteadyState(p, kFeedA, kFeedB, kTemperature);
  const WilliamsOttoState table = Table1();
  // Table 1 prints four decimals. Rounded the same way, every value is within one unit of
  // the last digit (NOTES.md); unrounded, x_b = 0.568515 is 1.15e-4 from 0.5684, so the
  // raw bound is one unit plus the half unit of the table's own rounding.
  for (int i = 0; i < kWilliamsOttoStates; ++i) {
    const double rounded = std::round(x[i] * 1e4) / 1e4;
    EXPECT_NEAR(rounded, table[i], 1e-4 + 1e-12) << "species " << i;
    EXPECT_NEAR(x[i], table[i], 1.5e-4) << "species " << i;
  }
  RecordProperty("steady_state",
                 ::testing::PrintToString(std::vector<double>(x.data(), x.data() + 6)));
}

TEST(WilliamsOttoTest, RhsVanishesAtSteadyState) {
  const WilliamsOttoParameters p;
  const WilliamsOttoState x = SolveWilliamsOttoSteadyState(p, kFeedA, kFeedB, kTemperature);
  const WilliamsOttoState dx = WilliamsOttoRhs(p, kFeedA, kFeedB, kTemperature, x);
  // The dilution rate F_r/ρV is about 6e-3 1/s: this is rounding level.
  EXPECT_LT(dx.lpNorm<Eigen::Infinity>(), 1e-15);
  // Table 1's four-digit values are close to, but not at, the steady state.
  EXPECT_GT(WilliamsOttoRhs(p, kFeedA, kFeedB, kTemperature, Table1()).lpNorm<Eigen::Infinity>(),
            1e-8);
}

TEST(WilliamsOttoTest, MassFractionsSumToOne) {
  const WilliamsOttoParameters p;
  const WilliamsOttoState x = SolveWilliamsOttoSteadyState(p, kFeedA, kFeedB, kTemperature);
  EXPECT_NEAR(x.sum(), 1.0, 1e-12);
  EXPECT_GT(x.minCoeff(), 0.0);
}

// Eqs. 19-24 written out again, term by term, with k_i per hour converted to 1/s.
TEST(WilliamsOttoTest, RhsMatchesEquations19To24) {
  const WilliamsOttoParameters p;
  WilliamsOttoState x;
  x << 0.21, 0.47, 0.06, 0.12, 0.04, 0.10;
  const double fa = 2.9, fb = 11.3, tr = 633.0;
  const double rho_v = 800.9 * 2.63;
  const double fr = fa + fb;
  const double k1 = 5.9755e9 / 3600.0 * std::exp(-12000.0 / tr);
  const double k2 = 2.5962e12 / 3600.0 * std::exp(-15000.0 / tr);
  const double k3 = 9.6283e15 / 3600.0 * std::exp(-20000.0 / tr);
  const double xa = x[0], xb = x[1], xc = x[2], xe = x[3], xg = x[4], xp = x[5];
  WilliamsOttoState expected;
  expected << fa / rho_v - k1 * xa * xb - xa * fr / rho_v,
      fb / rho_v - k1 * xa * xb - k2 * xb * xc - xb * fr / rho_v,
      2 * k1 * xa * xb - 2 * k2 * xb * xc - k3 * xc * xp - xc * fr / rho_v,
      2 * k2 * xb * xc - xe * fr / rho_v, 1.5 * k3 * xc * xp - xg * fr / rho_v,
      k2 * xb * xc - 0.5 * k3 * xc * xp - xp * fr / rho_v;
  const WilliamsOttoState dx = WilliamsOttoRhs(p, fa, fb, tr, x);
  for (int i = 0; i < kWilliamsOttoStates; ++i) {
    EXPECT_NEAR(dx[i], expected[i], 1e-15 + 1e-13 * std::abs(expected[i])) << "species " << i;
  }
}

// The reactions conserve mass, so d(Σx)/dt = F_r/ρV (1 - Σx) for any state.
TEST(WilliamsOttoTest, RhsConservesTotalMass) {
  const WilliamsOttoParameters p;
  WilliamsOttoState x;
  x << 0.3, 0.2, 0.15, 0.05, 0.1, 0.4;  // sums to 1.2
  const double fa = 4.1, fb = 7.5, tr = 650.0;
  const double dilution = (fa + fb) / (p.density * p.volume);
  EXPECT_NEAR(WilliamsOttoRhs(p, fa, fb, tr, x).sum(), dilution * (1.0 - x.sum()), 1e-16);
}

TEST(WilliamsOttoTest, JacobianMatchesFiniteDifferences) {
  const WilliamsOttoParameters p;
  WilliamsOttoState off_steady;
  off_steady << 0.21, 0.47, 0.06, 0.12, 0.04, 0.10;
  struct Point {
    double fa, fb, tr;
    WilliamsOttoState x;
  };
  const Point points[] = {
      {kFeedA, kFeedB, kTemperature, SolveWilliamsOttoSteadyState(p, kFeedA, kFeedB, kTemperature)},
      {2.9, 11.3, 633.0, off_steady},
      {3.4, 5.0, 600.0, off_steady},
  };
  for (const Point& point : points) {
    const WilliamsOttoJacobianMatrix analytic =
        WilliamsOttoJacobian(p, point.fa, point.fb, point.tr, point.x);
    for (int col = 0; col < kWilliamsOttoStates; ++col) {
      const double h = 1e-6;
      WilliamsOttoState plus = point.x, minus = point.x;
      plus[col] += h;
      minus[col] -= h;
      // Central differences: the RHS is quadratic in x, so they are exact up to rounding.
      const WilliamsOttoState column = (WilliamsOttoRhs(p, point.fa, point.fb, point.tr, plus) -
                                        WilliamsOttoRhs(p, point.fa, point.fb, point.tr, minus)) /
                                       (2 * h);
      for (int row = 0; row < kWilliamsOttoStates; ++row) {
        EXPECT_NEAR(analytic(row, col), column[row], 1e-9)
            << "row " << row << ", column " << col << " at T_r = " << point.tr;
      }
    }
  }
}

TEST(WilliamsOttoTest, SteadyStateAwayFromTable1) {
  const WilliamsOttoParameters p;
  struct Inputs {
    double fa, fb, tr;
  };
  // The training range of F_b (±5 kg/s), temperature moves, and far-off points where
  // Newton from Table 1 may not be enough.
  const Inputs cases[] = {{3.4, 4.76, 621}, {3.4, 14.76, 621}, {3.4, 9.76, 600},
                          {3.4, 9.76, 660}, {2.0, 9.76, 621},  {5.0, 9.76, 621},
                          {0.5, 20.0, 560}, {8.0, 1.0, 700},   {0.0, 9.76, 621}};
  for (const Inputs& in : cases) {
    SCOPED_TRACE(::testing::Message()
                 << "F_a = " << in.fa << ", F_b = " << in.fb << ", T_r = " << in.tr);
    const WilliamsOttoState x = SolveWilliamsOttoSteadyState(p, in.fa, in.fb, in.tr);
    const double dilution = (in.fa + in.fb) / (p.density * p.volume);
    EXPECT_LT(WilliamsOttoRhs(p, in.fa, in.fb, in.tr, x).lpNorm<Eigen::Infinity>(),
              1e-12 * dilution);
    EXPECT_NEAR(x.sum(), 1.0, 1e-12);
    EXPECT_GE(x.minCoeff(), -1e-12);
    // Stable: every eigenvalue of the Jacobian has a negative real part.
    const Eigen::VectorXcd eigenvalues =
        WilliamsOttoJacobian(p, in.fa, in.fb, in.tr, x).eigenvalues();
    EXPECT_LT(eigenvalues.real().maxCoeff(), 0.0);
  }
}

// Hot, B-starved conditions where Newton's method from Table 1 does not converge to a
// physical root, so the solver falls back to pseudo-transient continuation from the feed.
TEST(WilliamsOttoTest, SteadyStateFarFromTable1) {
  const WilliamsOttoParameters p;
  struct Inputs {
    double fa, fb, tr;
  };
  const Inputs cases[] = {{3.4, 0.1, 800}, {10.0, 1.0, 1000}, {3.4, 0.01, 1000}};
  for (const Inputs& in : cases) {
    SCOPED_TRACE(::testing::Message()
                 << "F_a = " << in.fa << ", F_b = " << in.fb << ", T_r = " << in.tr);
    const WilliamsOttoState x = SolveWilliamsOttoSteadyState(p, in.fa, in.fb, in.tr);
    const double dilution = (in.fa + in.fb) / (p.density * p.volume);
    EXPECT_LT(WilliamsOttoRhs(p, in.fa, in.fb, in.tr, x).lpNorm<Eigen::Infinity>(),
              1e-12 * dilution);
    EXPECT_NEAR(x.sum(), 1.0, 1e-12);
    EXPECT_GE(x.minCoeff(), -1e-12);
    EXPECT_GT(x[kXa], 0.8);  // A in excess, B nearly used up
    EXPECT_LT(x[kXb], 1e-4);
    const Eigen::VectorXcd eigenvalues =
        WilliamsOttoJacobian(p, in.fa, in.fb, in.tr, x).eigenvalues();
    EXPECT_LT(eigenvalues.real().maxCoeff(), 0.0);
  }
}

TEST(WilliamsOttoTest, SteadyStateRejectsMeaninglessInputs) {
  const WilliamsOttoParameters p;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(SolveWilliamsOttoSteadyState(p, nan, kFeedB, kTemperature), std::invalid_argument);
  EXPECT_THROW(SolveWilliamsOttoSteadyState(p, kFeedA, inf, kTemperature), std::invalid_argument);
  EXPECT_THROW(SolveWilliamsOttoSteadyState(p, kFeedA, kFeedB, nan), std::invalid_argument);
  EXPECT_THROW(SolveWilliamsOttoSteadyState(p, -0.1, kFeedB, kTemperature), std::invalid_argument);
  EXPECT_THROW(SolveWilliamsOttoSteadyState(p, 0.0, 0.0, kTemperature), std::invalid_argument);
  EXPECT_THROW(SolveWilliamsOttoSteadyState(p, kFeedA, kFeedB, 0.0), std::invalid_argument);
  WilliamsOttoParameters no_volume;
  no_volume.volume = 0.0;
  EXPECT_THROW(SolveWilliamsOttoSteadyState(no_volume, kFeedA, kFeedB, kTemperature),
               std::invalid_argument);
}

}  // namespace
}  // namespace neurodmc::plant
