#pragma once

// Helpers of the monitor tests: a folder per test process, a small loop shape, and wire
// samples of that shape whose values follow from k (so a test can compute what the monitor
// should have). The DDS domain of each test process: tests/support/test_domain.h.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "idl/types.h"
#include "tests/support/test_folder.h"
#include "tests/support/wait_until.h"
#include "tests/support/wire_samples.h"
#include "tools/monitor/log_meta.h"
#include "tools/monitor/loop_shape.h"
#include "tools/monitor/monitor.h"

namespace neurodmc::monitor::testing {

using neurodmc::testing::TestFolder;

// Two CVs, two MVs and one disturbance, like Wood-Berry; 4 samples a cycle.
inline LoopShape SmallShape(int cycle_samples = 4) {
  LoopShape shape;
  shape.num_outputs = 2;
  shape.num_inputs = 2;
  shape.num_disturbances = 1;
  shape.sample_time = 3.0;
  shape.cycle_samples = cycle_samples;
  return shape;
}

inline LogMeta SmallMeta(const std::string& loop_id, bool all_loops = false) {
  LogMeta meta;
  meta.domain = 7;
  meta.loop_id = all_loops ? std::string() : loop_id;
  meta.all_loops = all_loops;
  meta.shape = SmallShape();
  meta.names = {{"x_d", "x_b"}, {"R", "S"}, {"F"}};
  meta.units = {{"mol%", "mol%"}, {"lb/min", "lb/min"}, {"lb/min"}};
  meta.time_unit = "min";
  meta.config = "scenario.yaml";
  meta.started_at = NowIso8601();
  return meta;
}

// Values with awkward bits (non-terminating binary fractions), different for each k.
inline double Awkward(std::uint64_t k, int i) {
  return std::sin(0.37 * static_cast<double>(k) + 1.1 * i) / 3.0;
}

inline neurodmc::Measurement MakeMeasurement(const std::string& loop, std::uint64_t k) {
  neurodmc::Measurement m = neurodmc::testing::WireMeasurement(
      loop, k, 3.0 * static_cast<double>(k), {Awkward(k, 0), Awkward(k, 1)});
  m.applied_u({1.95 + Awkward(k, 2), 1.71 + Awkward(k, 3)});  // the readback
  return m;
}

inline neurodmc::Disturbance MakeDisturbance(const std::string& loop, std::uint64_t k) {
  return neurodmc::testing::WireDisturbance(loop, k, 3.0 * static_cast<double>(k),
                                            {k % 5 == 0 ? 0.5 : -0.25});
}

inline neurodmc::SetPoint MakeSetPoint(const std::string& loop, double t, double r0, double r1) {
  return neurodmc::testing::WireSetPoint(loop, t, {r0, r1});
}

inline neurodmc::ControlAction MakeControlAction(const std::string& loop, std::uint64_t k) {
  const double x = static_cast<double>(k);
  return neurodmc::testing::WireControlAction(loop, k, 3.0 * x, {0.1 * x, -0.2},
                                              {1.0 / 7.0, 0.01 * x},
                                              {0.1 * x + 1.0 / 7.0, -0.2 + 0.01 * x});
}

inline std::vector<double> SetPointAt(std::uint64_t k) {
  return {k < 6 ? 0.0 : 0.1 / 3.0, -1e-3 * static_cast<double>(k % 3)};
}

inline std::vector<double> DeltaUdAt(std::uint64_t k) {
  return {Awkward(k, 2) * 1e-2, -Awkward(k, 3) * 1e-3};
}

inline neurodmc::ControllerStatus MakeStatus(const std::string& loop, std::uint64_t k,
                                             bool accepted = true) {
  neurodmc::ControllerStatus s =
      neurodmc::testing::WireStatus(loop, k, 3.0 * static_cast<double>(k),
                                    {{0.001 * static_cast<double>(k), 0.002},
                                     DeltaUdAt(k),
                                     {Awkward(k, 4), Awkward(k, 5)},
                                     SetPointAt(k)});
  s.accepted(accepted);
  s.learning(true);
  s.auto_mode(true);
  s.training_error(1.0 / (1.0 + static_cast<double>(k)));
  s.compute_time_us(12.5);
  s.samples(k + 1);
  s.rejected(0);
  s.late(0);
  // x_b predicted at every fifth sample (a bad reading the controller handled).
  s.cv_state({0, static_cast<std::uint8_t>(k % 5 == 4 ? 1 : 0)});
  s.bad_reads(k / 5);
  return s;
}

// One whole sample k of @p loop (disturbance, measurement, control, status) into @p hub.
inline void Feed(Monitor& hub, std::uint64_t k, const std::string& loop = "a") {
  hub.Receive(MakeDisturbance(loop, k));
  hub.Receive(MakeMeasurement(loop, k));
  hub.Receive(MakeControlAction(loop, k));
  hub.Receive(MakeStatus(loop, k));
}

using neurodmc::testing::WaitUntil;

}  // namespace neurodmc::monitor::testing
