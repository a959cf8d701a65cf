#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "controller/controller_node.h"

namespace neurodmc::controller {

/// One loop's answer to a sample (or a clocked tick), for the transport to publish: the
/// control (U, U_c, U_n) and the status (the split, d̂, the set point, the learning state,
/// the counters). Plain values, so that it is read after the loop's lock is released; the
/// vectors keep their capacity, so a report reused for the next answer allocates nothing.
struct LoopReport {
  std::string_view loop_id;      ///< the loop's own id (lives as long as the loop)
  bool publish_control = false;  ///< false: the status alone (superseded, out of order)
  bool checkpoint_due = false;   ///< queue a checkpoint once the answer is published
  /// A hot standby's answer: not published (the driver answers); when awaits_driver, the
  /// standby waits for the driver's answer to this sample (LoopInstance::takeover_deadline).
  bool follows = false;
  bool awaits_driver = false;
  std::uint64_t handled = 0;  ///< answers of this loop so far, this one included
  std::uint64_t sequence_number = 0;
  double sample_time = 0.0;
  // The control: absolute MVs, and U_c and U_n in deviations.
  std::vector<double> u, u_dmc, u_network;
  // The status.
  std::vector<double> delta_u_model, delta_u_disturbance, disturbance_estimate, setpoint;
  bool accepted = false;
  bool learning = false;
  bool auto_mode = true;
  double training_error = 0.0;
  double compute_time_us = 0.0;
  bool readback = false;                ///< the sample carried the applied MVs
  bool learning_paused = false;         ///< the learning supervisor paused learning
  std::uint32_t learning_warnings = 0;  ///< the learning watch's (learner::LearningWarning bits)
  /// Per MV: its network output sat at its bound in the last window the watch judged; and
  /// the learner's output (per MV) and input (per disturbance) scales. Empty without a network.
  std::vector<bool> network_output_at_bound;
  std::vector<double> network_output_scale, network_input_scale;
  /// Per CV, its CvState (GOOD, PRED, DROP, SHED), and the bad readings handled so far.
  std::vector<std::uint8_t> cv_state;
  std::uint64_t bad_reads = 0;
  NodeCounters counters;
  /// Which controller drives (ControllerStatus.drive_term, took_over_at): 0 for the one that
  /// drove from the start; a standby that took over, the term it replaced + 1, and the sample
  /// of its first answer.
  std::uint32_t drive_term = 0;
  std::uint64_t took_over_at = 0;
};

}  // namespace neurodmc::controller
