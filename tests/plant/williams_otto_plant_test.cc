#include "plant/williams_otto_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "tests/support/malloc_counter.h"

namespace neurodmc::plant {
namespace {

using neurodmc::testing::MallocCounter;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::VectorXd Vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double value : values) v[i++] = value;
  return v;
}

// An independent reference: classical RK4 with a fixed step on WilliamsOttoRhs, with
// the inputs held over the interval. The slowest eigenvalue is ~1e-2 1/s, so a step of
// 0.01 s leaves a truncation error far below the integrator's tolerances.
WilliamsOttoState Rk4(const WilliamsOttoParameters& p, double feed_a, double feed_b,
                      double temperature, WilliamsOttoState x, double duration_s, double step_s) {
  const long steps = std::lround(duration_s / step_s);
  const double h = duration_s / static_cast<double>(steps);
  const auto f = [&](const WilliamsOttoState& s) {
    return WilliamsOttoRhs(p, feed_a, feed_b, temperature, s);
  };
  for (long i = 0; i < steps; ++i) {
    const WilliamsOttoState k1 = f(x);
    const WilliamsOttoState k2 = f(x + 0.5 * h * k1);
    const WilliamsOttoState k3 = f(x + 0.5 * h * k2);
    const WilliamsOttoState k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

struct Sample {
  double delta_feed_a;       // kg/s
  double delta_temperature;  // °R
  double delta_feed_b;       // kg/s
};

// Steps in F_a, then T_r, then F_b, and back, each held over a few 1-min samples.
std::vector<Sample> StepScenario() {
  return {{0.0, 0.0, 0.0},   {0.4, 0.0, 0.0},  {0.4, 0.0, 0.0},  {0.4, 6.0, 0.0},
          {0.4, 6.0, 0.0},   {0.4, 6.0, -3.0}, {0.4, 6.0, -3.0}, {-0.5, -4.0, 4.5},
          {-0.5, -4.0, 4.5}, {0.0, 0.0, 0.0},  {0.0, 0.0, 0.0}};
}

TEST(WilliamsOttoPlantTest, StartsAtSteadyState) {
  const WilliamsOttoParameters p;
  const WilliamsOttoOperatingPoint op;
  WilliamsOttoPlant plant(p, op);
  EXPECT_EQ(plant.num_inputs(), 2);
  EXPECT_EQ(plant.num_outputs(), 2);
  EXPECT_EQ(plant.num_disturbances(), 1);
  EXPECT_EQ(plant.sample_time(), 1.0);
  ASSERT_EQ(plant.output().size(), 2);
  EXPECT_EQ(plant.output(), Eigen::VectorXd::Zero(2));
  const WilliamsOttoState expected =
      SolveWilliamsOttoSteadyState(p, op.feed_a, op.feed_b, op.temperature);
  EXPECT_EQ(plant.steady_state(), expected);
  EXPECT_EQ(plant.state(), expected);
}

TEST(WilliamsOttoPlantTest, ConstructorRejectsBadArguments) {
  const WilliamsOttoParameters p;
  const WilliamsOttoOperatingPoint op;
  EXPECT_THROW(WilliamsOttoPlant(p, op, 0.0), std::invalid_argument);
  EXPECT_THROW(WilliamsOttoPlant(p, op, -1.0), std::invalid_argument);
  EXPECT_THROW(WilliamsOttoPlant(p, op, kNan), std::invalid_argument);
  EXPECT_THROW(WilliamsOttoPlant(p, op, 1.0, IntegratorTolerances{0.0, 1e-12}),
               std::invalid_argument);
  EXPECT_THROW(WilliamsOttoPlant(p, op, 1.0, IntegratorTolerances{1e-8, -1.0}),
               std::invalid_argument);
  EXPECT_THROW(WilliamsOttoPlant(p, op, 1.0, IntegratorTolerances{kNan, 1e-12}),
               std::invalid_argument);
  WilliamsOttoOperatingPoint no_temperature;
  no_temperature.temperature = 0.0;
  EXPECT_THROW(WilliamsOttoPlant(p, no_temperature), std::invalid_argument);
}

TEST(WilliamsOttoPlantTest, SteadyStateIsFixedPoint) {
  WilliamsOttoPlant plant({}, {});
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(1);
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(plant.Advance(u, d), AdvanceStatus::kOk) << "sample " << k;
    EXPECT_LT(plant.output().lpNorm<Eigen::Infinity>(), 1e-9) << "sample " << k;
  }
  EXPECT_LT((plant.state() - plant.steady_state()).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(WilliamsOttoPlantTest, MatchesRk4Reference) {
  const WilliamsOttoParameters p;
  const WilliamsOttoOperatingPoint op;
  WilliamsOttoPlant plant(p, op);
  WilliamsOttoState reference = plant.steady_state();
  double max_error = 0.0;
  int k = 0;
  for (const Sample& s : StepScenario()) {
    SCOPED_TRACE(::testing::Message() << "sample " << k++);
    ASSERT_EQ(plant.Advance(Vec({s.delta_feed_a, s.delta_temperature}), Vec({s.delta_feed_b})),
              AdvanceStatus::kOk);
    reference = Rk4(p, op.feed_a + s.delta_feed_a, op.feed_b + s.delta_feed_b,
                    op.temperature + s.delta_temperature, reference, 60.0, 0.01);
    // rtol 1e-8 on fractions below 1: Cash-Karp stays within 2.5e-11 over the scenario
    // (CVODE's Adams-Moulton, until 2026-12, within 3.5e-9).
    for (int i = 0; i < kWilliamsOttoStates; ++i) {
      EXPECT_NEAR(plant.state()[i], reference[i], 1e-9) << "species " << i;
    }
    EXPECT_NEAR(plant.output()[0], reference[kXc] - plant.steady_state()[kXc], 1e-9);
    EXPECT_NEAR(plant.output()[1], reference[kXg] - plant.steady_state()[kXg], 1e-9);
    max_error = std::max(max_error, (plant.state() - reference).lpNorm<Eigen::Infinity>());
  }
  // The inputs really moved the plant: the comparison is not of two steady states.
  EXPECT_GT((reference - plant.steady_state()).lpNorm<Eigen::Infinity>(), 1e-3);
  RecordProperty("max_abs_error_vs_rk4", ::testing::PrintToString(max_error));
}

TEST(WilliamsOttoPlantTest, SampleTimeScalesIntegration) {
  const WilliamsOttoParameters p;
  const WilliamsOttoOperatingPoint op;
  WilliamsOttoPlant plant(p, op, 2.5);
  ASSERT_EQ(plant.Advance(Vec({0.3, -3.0}), Vec({1.0})), AdvanceStatus::kOk);
  const WilliamsOttoState reference = Rk4(p, op.feed_a + 0.3, op.feed_b + 1.0, op.temperature - 3.0,
                                          plant.steady_state(), 150.0, 0.01);
  EXPECT_LT((plant.state() - reference).lpNorm<Eigen::Infinity>(), 1e-7);
}

TEST(WilliamsOttoPlantTest, SettlesAtNewSteadyState) {
  const WilliamsOttoParameters p;
  const WilliamsOttoOperatingPoint op;
  WilliamsOttoPlant plant(p, op);
  const Eigen::VectorXd u = Vec({0.2, 4.0});
  const Eigen::VectorXd d = Vec({-2.0});
  for (int k = 0; k < 120; ++k) ASSERT_EQ(plant.Advance(u, d), AdvanceStatus::kOk);
  const WilliamsOttoState expected =
      SolveWilliamsOttoSteadyState(p, op.feed_a + 0.2, op.feed_b - 2.0, op.temperature + 4.0);
  EXPECT_LT((plant.state() - expected).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_NEAR(plant.output()[0], expected[kXc] - plant.steady_state()[kXc], 1e-8);
  EXPECT_NEAR(plant.output()[1], expected[kXg] - plant.steady_state()[kXg], 1e-8);
}

// Driven from Table 1 to a hot, B-starved point (where the steady-state solver needs its
// fallback), the integrated plant settles where the solver says it should.
TEST(WilliamsOttoPlantTest, SettlesAtFarSteadyState) {
  const WilliamsOttoParameters p;
  const WilliamsOttoOperatingPoint op;
  WilliamsOttoPlant plant(p, op);
  const double feed_a = 3.4, feed_b = 0.1, temperature = 800.0;
  const Eigen::VectorXd u = Vec({feed_a - op.feed_a, temperature - op.temperature});
  const Eigen::VectorXd d = Vec({feed_b - op.feed_b});
  // The residence time ρV/F_r is about 10 min here: 400 min is 40 of them.
  for (int k = 0; k < 400; ++k) ASSERT_EQ(plant.Advance(u, d), AdvanceStatus::kOk);
  const WilliamsOttoState expected = SolveWilliamsOttoSteadyState(p, feed_a, feed_b, temperature);
  EXPECT_LT((plant.state() - expected).lpNorm<Eigen::Infinity>(), 1e-8);
}

// Moves the plant off its steady state, so that "unchanged" below means something.
void MoveOffSteadyState(WilliamsOttoPlant& plant) {
  ASSERT_EQ(plant.Advance(Vec({0.3, 5.0}), Vec({-1.0})), AdvanceStatus::kOk);
  ASSERT_GT(plant.output().lpNorm<Eigen::Infinity>(), 1e-5);
}

void ExpectRefused(WilliamsOttoPlant& plant, const Eigen::VectorXd& u, const Eigen::VectorXd& d,
                   AdvanceStatus expected) {
  const WilliamsOttoState state = plant.state();
  const Eigen::VectorXd output = plant.output();
  EXPECT_EQ(plant.Advance(u, d), expected) << "u = " << u.transpose() << ", d = " << d.transpose();
  EXPECT_EQ(plant.state(), state);
  EXPECT_EQ(plant.output(), output);
}

TEST(WilliamsOttoPlantTest, BadInputSizeLeavesStateUnchanged) {
  WilliamsOttoPlant plant({}, {});
  MoveOffSteadyState(plant);
  ExpectRefused(plant, Vec({0.1}), Vec({0.0}), AdvanceStatus::kBadInputSize);
  ExpectRefused(plant, Vec({0.1, 0.0, 0.0}), Vec({0.0}), AdvanceStatus::kBadInputSize);
  ExpectRefused(plant, Vec({0.1, 0.0}), Eigen::VectorXd(), AdvanceStatus::kBadInputSize);
  ExpectRefused(plant, Vec({0.1, 0.0}), Vec({0.0, 0.0}), AdvanceStatus::kBadInputSize);
  // Size is checked before finiteness.
  ExpectRefused(plant, Vec({kNan}), Vec({0.0}), AdvanceStatus::kBadInputSize);
}

TEST(WilliamsOttoPlantTest, NonFiniteInputLeavesStateUnchanged) {
  WilliamsOttoPlant plant({}, {});
  MoveOffSteadyState(plant);
  ExpectRefused(plant, Vec({kNan, 0.0}), Vec({0.0}), AdvanceStatus::kNonFiniteInput);
  ExpectRefused(plant, Vec({0.0, kInf}), Vec({0.0}), AdvanceStatus::kNonFiniteInput);
  ExpectRefused(plant, Vec({0.0, 0.0}), Vec({-kInf}), AdvanceStatus::kNonFiniteInput);
  ExpectRefused(plant, Vec({0.0, 0.0}), Vec({kNan}), AdvanceStatus::kNonFiniteInput);
  // The plant still works afterwards, from where it was.
  EXPECT_EQ(plant.Advance(Vec({0.0, 0.0}), Vec({0.0})), AdvanceStatus::kOk);
}

TEST(WilliamsOttoPlantTest, PhysicallyMeaninglessInputLeavesStateUnchanged) {
  const WilliamsOttoOperatingPoint op;
  WilliamsOttoPlant plant({}, op);
  MoveOffSteadyState(plant);
  // F_a < 0, F_b < 0, F_a + F_b = 0, T_r = 0 and T_r < 0 in absolute terms.
  ExpectRefused(plant, Vec({-op.feed_a - 0.1, 0.0}), Vec({0.0}), AdvanceStatus::kInvalidInput);
  ExpectRefused(plant, Vec({0.0, 0.0}), Vec({-op.feed_b - 0.1}), AdvanceStatus::kInvalidInput);
  ExpectRefused(plant, Vec({-op.feed_a, 0.0}), Vec({-op.feed_b}), AdvanceStatus::kInvalidInput);
  ExpectRefused(plant, Vec({0.0, -op.temperature}), Vec({0.0}), AdvanceStatus::kInvalidInput);
  ExpectRefused(plant, Vec({0.0, -700.0}), Vec({0.0}), AdvanceStatus::kInvalidInput);
  // One feed shut off is a real operating condition.
  EXPECT_EQ(plant.Advance(Vec({-op.feed_a, 0.0}), Vec({0.0})), AdvanceStatus::kOk);
}

TEST(WilliamsOttoPlantTest, SolverFailureLeavesStateUnchanged) {
  WilliamsOttoPlant plant({}, {});
  MoveOffSteadyState(plant);
  // Finite and physically admissible, but beyond what double precision can integrate.
  ExpectRefused(plant, Vec({1e300, 0.0}), Vec({0.0}), AdvanceStatus::kSolverFailure);
  ExpectRefused(plant, Vec({0.0, 0.0}), Vec({1e200}), AdvanceStatus::kSolverFailure);
  // The integrator is re-initialised at every sample, so the plant carries on normally.
  WilliamsOttoPlant twin({}, {});
  MoveOffSteadyState(twin);
  ASSERT_EQ(plant.Advance(Vec({0.1, 1.0}), Vec({0.5})), AdvanceStatus::kOk);
  ASSERT_EQ(twin.Advance(Vec({0.1, 1.0}), Vec({0.5})), AdvanceStatus::kOk);
  EXPECT_EQ(plant.state(), twin.state());
}

TEST(WilliamsOttoPlantTest, ResetRestoresSteadyState) {
  WilliamsOttoPlant plant({}, {});
  std::vector<Eigen::VectorXd> first_run;
  for (const Sample& s : StepScenario()) {
    ASSERT_EQ(plant.Advance(Vec({s.delta_feed_a, s.delta_temperature}), Vec({s.delta_feed_b})),
              AdvanceStatus::kOk);
    first_run.push_back(plant.output());
  }
  ASSERT_GT(plant.output().lpNorm<Eigen::Infinity>(), 1e-5);
  plant.Reset();
  EXPECT_EQ(plant.state(), plant.steady_state());
  EXPECT_EQ(plant.output(), Eigen::VectorXd::Zero(2));
  EXPECT_EQ(plant.last_step_count(), 0);
  // A replay after Reset is bit-identical to the first run.
  std::size_t k = 0;
  for (const Sample& s : StepScenario()) {
    ASSERT_EQ(plant.Advance(Vec({s.delta_feed_a, s.delta_temperature}), Vec({s.delta_feed_b})),
              AdvanceStatus::kOk);
    EXPECT_EQ(plant.output(), first_run[k]) << "sample " << k;
    ++k;
  }
}

TEST(WilliamsOttoPlantTest, TwoPlantsGiveBitIdenticalOutputs) {
  WilliamsOttoPlant a({}, {});
  WilliamsOttoPlant b({}, {});
  int k = 0;
  for (const Sample& s : StepScenario()) {
    const Eigen::VectorXd u = Vec({s.delta_feed_a, s.delta_temperature});
    const Eigen::VectorXd d = Vec({s.delta_feed_b});
    ASSERT_EQ(a.Advance(u, d), AdvanceStatus::kOk);
    ASSERT_EQ(b.Advance(u, d), AdvanceStatus::kOk);
    EXPECT_EQ(a.output(), b.output()) << "sample " << k;
    EXPECT_EQ(a.state(), b.state()) << "sample " << k;
    ++k;
  }
}

TEST(WilliamsOttoPlantTest, AdvanceDoesNotAllocate) {
  if (!MallocCounter::supported()) GTEST_SKIP() << "malloc interposition is off (sanitizer)";
  WilliamsOttoPlant plant({}, {});
  Eigen::VectorXd u(2), d(1), bad_size(3);
  u << 0.3, 5.0;
  d << -2.0;
  bad_size.setZero();
  Eigen::VectorXd nan_u(2), invalid_u(2), failing_u(2);
  nan_u << kNan, 0.0;
  invalid_u << -10.0, 0.0;
  failing_u << 1e300, 0.0;
  std::size_t allocations = 0;
  AdvanceStatus statuses[8];
  {
    MallocCounter counter;
    // From the very first call after construction, through failures and a Reset.
    statuses[0] = plant.Advance(u, d);
    statuses[1] = plant.Advance(u, d);
    statuses[2] = plant.Advance(bad_size, d);
    statuses[3] = plant.Advance(nan_u, d);
    statuses[4] = plant.Advance(invalid_u, d);
    statuses[5] = plant.Advance(failing_u, d);
    plant.Reset();
    statuses[6] = plant.Advance(u, d);
    u.setZero();
    statuses[7] = plant.Advance(u, d);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(statuses[0], AdvanceStatus::kOk);
  EXPECT_EQ(statuses[1], AdvanceStatus::kOk);
  EXPECT_EQ(statuses[2], AdvanceStatus::kBadInputSize);
  EXPECT_EQ(statuses[3], AdvanceStatus::kNonFiniteInput);
  EXPECT_EQ(statuses[4], AdvanceStatus::kInvalidInput);
  EXPECT_EQ(statuses[5], AdvanceStatus::kSolverFailure);
  EXPECT_EQ(statuses[6], AdvanceStatus::kOk);
  EXPECT_EQ(statuses[7], AdvanceStatus::kOk);
}

// Found by tests/fuzz: a reactor temperature far above its range makes the reaction stiff,
// and the explicit integrator took 100,000 steps before it gave up. It now gives up after
// 5,000, the state as it was; a temperature within reach of the range still integrates.
TEST(WilliamsOttoPlantTest, AStiffSampleFarOutsideTheRangeIsRefusedNotCrawledThrough) {
  WilliamsOttoPlant plant({}, {});
  const WilliamsOttoState before = plant.state();
  EXPECT_EQ(plant.Advance(Vec({0.0, 1500.0}), Vec({0.0})), AdvanceStatus::kSolverFailure);
  EXPECT_EQ(plant.state(), before);
  ASSERT_EQ(plant.Advance(Vec({0.0, 100.0}), Vec({0.0})), AdvanceStatus::kOk);
  EXPECT_LT(plant.last_step_count(), 5000);
}

TEST(WilliamsOttoPlantTest, ReportsSolverSteps) {
  WilliamsOttoPlant plant({}, {});
  EXPECT_EQ(plant.last_step_count(), 0);
  ASSERT_EQ(plant.Advance(Vec({0.3, 5.0}), Vec({-2.0})), AdvanceStatus::kOk);
  EXPECT_GT(plant.last_step_count(), 0);
  EXPECT_LT(plant.last_step_count(), 1000);
}

// The integrator's work is deterministic, so it is checked, not timed: on the input steps
// of MatchesRk4Reference, Cash-Karp takes about 10 steps a sample (CVODE's Adams-Moulton
// took about 21, its BDF about 35; plant/INTEGRATION.md). A change of method or settings
// that costs more steps shows here.
TEST(WilliamsOttoPlantTest, StepScenarioCostsFewSolverSteps) {
  WilliamsOttoPlant plant({}, {});
  long steps = 0;
  long samples = 0;
  for (const Sample& s : StepScenario()) {
    ASSERT_EQ(plant.Advance(Vec({s.delta_feed_a, s.delta_temperature}), Vec({s.delta_feed_b})),
              AdvanceStatus::kOk);
    steps += plant.last_step_count();
    ++samples;
  }
  const double mean = static_cast<double>(steps) / static_cast<double>(samples);
  RecordProperty("integrator_steps_per_sample", ::testing::PrintToString(mean));
  EXPECT_LE(mean, 12.0);
}

}  // namespace
}  // namespace neurodmc::plant
