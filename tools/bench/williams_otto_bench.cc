// One 1-min sample of the Williams-Otto reactor on ARKODE (Cash-Karp explicit Runge-Kutta).
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "plant/williams_otto_plant.h"

using neurodmc::plant::AdvanceStatus;
using neurodmc::plant::WilliamsOttoPlant;

// One sample with a constant small input (ΔF_a = 0.1 kg/s, ΔT_r = 1 °R, ΔF_b = -0.5 kg/s)
// from the steady state. Each iteration resets first (a copy and ERKStepReInit, cheap next
// to the integration): left to run on, the plant would settle at the new steady state
// and the samples would become the trivial 3-step ones. The counter reports the integrator's steps.
static void BM_WilliamsOttoSample(benchmark::State& state) {
  WilliamsOttoPlant plant({}, {}, 1.0);
  Eigen::VectorXd u(2);
  Eigen::VectorXd d(1);
  u << 0.1, 1.0;
  d << -0.5;
  long steps = 0;
  long failures = 0;
  for (auto _ : state) {
    plant.Reset();
    const AdvanceStatus status = plant.Advance(u, d);
    if (status != AdvanceStatus::kOk) ++failures;
    steps += plant.last_step_count();
    benchmark::DoNotOptimize(plant.output().data());
    benchmark::ClobberMemory();
  }
  if (failures > 0) state.SkipWithError("Advance failed");
  state.counters["steps_per_sample"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_WilliamsOttoSample);
