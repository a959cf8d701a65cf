#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace neurodmc::plant {

/// One sample k of a plant-side run: what goes on the wire, and what its ISE is over.
struct PlantSample {
  std::uint64_t sequence_number = 0;
  double sample_time = 0.0;     ///< plant time, in the plant's time unit
  Eigen::VectorXd measurement;  ///< y(k) as published (absolute engineering values)
  Eigen::VectorXd disturbance;  ///< d(k) as published; empty: there is none to publish
  Eigen::VectorXd setpoint;     ///< r in force from sample k on, as published; empty: none
  /// The readback: the absolute MVs in force from sample k−1 to k, as published; empty: not
  /// known. A source that knows them (a recording) fills it; otherwise the runner does.
  Eigen::VectorXd applied_u;
  /// The noise-free y(k) and r(k) as deviations from the operating point, which is what the
  /// in-process experiments' ISE sums; empty: the run has no ISE.
  Eigen::VectorXd output_deviation;
  Eigen::VectorXd setpoint_deviation;
  /// A control is due before sample k's tick (not between the controller's samples, where a
  /// plant publishes faster than its controller's period).
  bool control_due = true;
  /// A ControllerStatus answers sample k as well as a control does (a recorded sample that
  /// no control answered, e.g. a rejected measurement).
  bool status_answers = false;
};

}  // namespace neurodmc::plant
