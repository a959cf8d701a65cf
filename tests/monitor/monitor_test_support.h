#pragma once

// Helpers of the monitor tests: a folder and a DDS domain per test process, a small loop
// shape, and wire samples of that shape whose values follow from k (so a test can compute
// what the monitor should have).

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/wait_until.h"
#include "idl/types.h"
#include "tools/monitor/log_meta.h"
#include "tools/monitor/loop_shape.h"

namespace neurodmc::monitor::testing {

// ctest runs each test in its own process, so the PID gives each its own domain (the same
// range as the idl tests: 100-199).
inline int TestDomain() { return 100 + static_cast<int>(getpid() % 100); }

inline std::string TestFolder(const std::string& name) {
  const std::string folder =
      ::testing::TempDir() + "neurodmc-monitor-" + name + "-" + std::to_string(getpid());
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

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
  neurodmc::Measurement m;
  m.loop_id(loop);
  m.sequence_number(k);
  m.sample_time(3.0 * static_cast<double>(k));
  m.values({Awkward(k, 0), Awkward(k, 1)});
  return m;
}

inline neurodmc::Disturbance MakeDisturbance(const std::string& loop, std::uint64_t k) {
  neurodmc::Disturbance d;
  d.loop_id(loop);
  d.sequence_number(k);
  d.sample_time(3.0 * static_cast<double>(k));
  d.values({k % 5 == 0 ? 0.5 : -0.25});
  return d;
}

inline neurodmc::SetPoint MakeSetPoint(const std::string& loop, double t, double r0, double r1) {
  neurodmc::SetPoint p;
  p.loop_id(loop);
  p.sample_time(t);
  p.values({r0, r1});
  return p;
}

inline neurodmc::ControlAction MakeControlAction(const std::string& loop, std::uint64_t k) {
  neurodmc::ControlAction c;
  c.loop_id(loop);
  c.sequence_number(k);
  c.sample_time(3.0 * static_cast<double>(k));
  c.u_dmc({0.1 * static_cast<double>(k), -0.2});
  c.u_network({1.0 / 7.0, 0.01 * static_cast<double>(k)});
  c.u({0.1 * static_cast<double>(k) + 1.0 / 7.0, -0.2 + 0.01 * static_cast<double>(k)});
  return c;
}

inline std::vector<double> SetPointAt(std::uint64_t k) {
  return {k < 6 ? 0.0 : 0.1 / 3.0, -1e-3 * static_cast<double>(k % 3)};
}

inline std::vector<double> DeltaUdAt(std::uint64_t k) {
  return {Awkward(k, 2) * 1e-2, -Awkward(k, 3) * 1e-3};
}

inline neurodmc::ControllerStatus MakeStatus(const std::string& loop, std::uint64_t k,
                                             bool accepted = true) {
  neurodmc::ControllerStatus s;
  s.loop_id(loop);
  s.sequence_number(k);
  s.sample_time(3.0 * static_cast<double>(k));
  s.delta_u_model({0.001 * static_cast<double>(k), 0.002});
  s.delta_u_disturbance(DeltaUdAt(k));
  s.disturbance_estimate({Awkward(k, 4), Awkward(k, 5)});
  s.setpoint(SetPointAt(k));
  s.accepted(accepted);
  s.learning(true);
  s.auto_mode(true);
  s.training_error(1.0 / (1.0 + static_cast<double>(k)));
  s.compute_time_us(12.5);
  s.samples(k + 1);
  s.rejected(0);
  s.late(0);
  return s;
}

using neurodmc::testing::WaitUntil;

}  // namespace neurodmc::monitor::testing
