#pragma once

// Wire samples for tests: every field of a topic set in one call, so a test names only the
// values it cares about, and a field added to the contract is filled here once.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "idl/types.h"

namespace neurodmc::testing {

inline neurodmc::Measurement WireMeasurement(const std::string& loop, std::uint64_t k,
                                             double sample_time, std::vector<double> values) {
  neurodmc::Measurement m;
  m.loop_id(loop);
  m.sequence_number(k);
  m.sample_time(sample_time);
  m.values(std::move(values));
  return m;
}

inline neurodmc::Disturbance WireDisturbance(const std::string& loop, std::uint64_t k,
                                             double sample_time, std::vector<double> values) {
  neurodmc::Disturbance d;
  d.loop_id(loop);
  d.sequence_number(k);
  d.sample_time(sample_time);
  d.values(std::move(values));
  return d;
}

inline neurodmc::SetPoint WireSetPoint(const std::string& loop, double sample_time,
                                       std::vector<double> values) {
  neurodmc::SetPoint p;
  p.loop_id(loop);
  p.sample_time(sample_time);
  p.values(std::move(values));
  return p;
}

// u = u_dmc + u_network is the caller's to keep (a test may break it on purpose).
inline neurodmc::ControlAction WireControlAction(const std::string& loop, std::uint64_t k,
                                                 double sample_time, std::vector<double> u_dmc,
                                                 std::vector<double> u_network,
                                                 std::vector<double> u) {
  neurodmc::ControlAction c;
  c.loop_id(loop);
  c.sequence_number(k);
  c.sample_time(sample_time);
  c.u_dmc(std::move(u_dmc));
  c.u_network(std::move(u_network));
  c.u(std::move(u));
  return c;
}

// The vectors of a controller status; the flags and counters follow from k in each test.
struct StatusVectors {
  std::vector<double> delta_u_model;
  std::vector<double> delta_u_disturbance;
  std::vector<double> disturbance_estimate;
  std::vector<double> setpoint;
};

inline neurodmc::ControllerStatus WireStatus(const std::string& loop, std::uint64_t k,
                                             double sample_time, StatusVectors vectors) {
  neurodmc::ControllerStatus s;
  s.loop_id(loop);
  s.sequence_number(k);
  s.sample_time(sample_time);
  s.delta_u_model(std::move(vectors.delta_u_model));
  s.delta_u_disturbance(std::move(vectors.delta_u_disturbance));
  s.disturbance_estimate(std::move(vectors.disturbance_estimate));
  s.setpoint(std::move(vectors.setpoint));
  return s;
}

}  // namespace neurodmc::testing
