#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "idl/learning_warnings.h"
#include "idl/types.h"
#include "tools/metrics/cycle_accumulator.h"
#include "tools/monitor/loop_shape.h"

namespace neurodmc::monitor {

/// One sample k of a loop with every topic joined: what the CSV export writes. A vector is
/// empty where its topic did not arrive (or had the wrong length).
struct JoinedSample {
  std::uint64_t sequence_number = 0;
  double sample_time = 0.0;  ///< the measurement's (else the status's, else the action's)
  bool has_measurement = false;
  bool has_status = false;
  bool accepted = false;  ///< the status said the controller used the measurement
  bool in_ise = false;    ///< the sample went into its cycle's ISE
  Eigen::VectorXd y, r, d, u, u_dmc, u_network, delta_u_model, delta_u_disturbance,
      disturbance_estimate;
  /// Per CV, the status's CvState code (0 GOOD, 1 PRED, 2 DROP, 3 SHED); empty: not known.
  Eigen::VectorXd cv_state;
};

/// The ISE of one complete cycle.
struct CycleResult {
  std::uint64_t cycle = 0;  ///< 1-based
  std::uint64_t first_sequence = 0;
  metrics::CycleStats stats;
};

/// Counts of one loop.
struct LoopCounters {
  std::uint64_t measurements = 0, disturbances = 0, set_points = 0, control_actions = 0,
                statuses = 0;  ///< samples received per topic
  /// Measurements with a sequence number above every earlier one: the plant's samples, not
  /// counting repeats (a lockstep plant re-offers an unanswered sample) or stragglers.
  std::uint64_t samples = 0;
  /// Wrong length (not joined) or not finite (joined with the bad CVs empty, out of the ISE,
  /// unless a finite one of the same sample comes).
  std::uint64_t invalid_measurements = 0;
  std::uint64_t stale = 0;         ///< for a sample already joined (ignored)
  std::uint64_t joined = 0;        ///< samples handed on (JoinedSample)
  std::uint64_t in_ise = 0;        ///< joined samples that went into an ISE sum
  std::uint64_t not_accepted = 0;  ///< statuses with accepted = false
  /// The controller's counters (ControllerStatus.rejected / .late / ...), summed over
  /// controller restarts (a counter that falls marks one): held and overridden from the
  /// readback, the limits' constrained and guarded, the supervisor's rollbacks.
  std::uint64_t rejected = 0, late = 0;
  std::uint64_t held = 0, overridden = 0, constrained = 0, qp_failures = 0, guarded = 0,
                rollbacks = 0;
  /// Joined samples whose status had each learning warning in force, in the order of
  /// dds::kLearningWarningNames (ControllerStatus.learning_warnings).
  std::array<std::uint64_t, std::size(dds::kLearningWarningNames)> warning_samples{};
  /// Per MV: marked at its bound in a joined status with the output-at-bound warning.
  std::vector<bool> output_at_bound_mvs;
};

/// The latest value of each signal, for the live view (not joined: each as it came).
struct LatestValues {
  std::optional<std::uint64_t> sequence_number;  ///< of the latest valid measurement
  double sample_time = 0.0;
  Eigen::VectorXd y, r, u, u_dmc, u_network, delta_u_disturbance;
  bool have_status = false, learning = false, auto_mode = false;
  bool learning_paused = false;         ///< the learning supervisor rolled back and paused learning
  bool readback = false;                ///< the plant sends the applied MVs
  std::uint32_t learning_warnings = 0;  ///< the learning watch's warnings in force
  /// Which controller drives: 0 the one that drove from the start; else a hot standby that
  /// took over at sample took_over_at (ControllerStatus.drive_term).
  std::uint32_t drive_term = 0;
  std::uint64_t took_over_at = 0;
  std::vector<bool> network_output_at_bound;  ///< per MV (empty without a network)
  /// The learner's scales: per MV (output) and per disturbance (input); empty without one.
  Eigen::VectorXd network_output_scale, network_input_scale;
  /// Per CV, its CvState code (ControllerStatus.cv_state; empty: not known), and the bad
  /// readings the controller handled.
  std::vector<std::uint8_t> cv_state;
  std::uint64_t bad_reads = 0;
};

/// Joins the topics of one loop by sequence number and sums the ISE of each cycle with
/// CycleAccumulator, in sequence order, so that the figures are bit-identical to the
/// in-process experiment's for the same samples: Add(y(k), r(k), ΔU_d(k)) with y from
/// Measurement k and r (the set point the controller used) and ΔU_d from ControllerStatus k.
///
/// Joining: for each k it keeps the first valid measurement (right length, finite), the
/// first accepted status (else the first status), the first control action and the first
/// valid disturbance. Sample k is final, and handed on in sequence order, once each topic
/// either has its item for k or has moved past k (an accepted status, a valid measurement or
/// disturbance, or any action, with a larger sequence number: each comes from one writer,
/// in order). Finish() makes every pending sample final; so does keeping more than
/// kMaxPending (a topic that never comes, e.g. no controller). Items for a sample already
/// handed on are counted as stale and ignored.
///
/// Cycles: sample k belongs to cycle k / cycle_samples + 1. A cycle is reported when all its
/// samples were joined with a valid measurement and a status of the right sizes (accepted
/// or not: a rejected measurement's status still carries the set point); others (a monitor
/// that started late, a lost sample) are not. Not thread-safe.
class LoopView {
 public:
  using JoinedSink = std::function<void(const JoinedSample&)>;
  using CycleSink = std::function<void(const CycleResult&)>;
  static constexpr std::size_t kMaxPending = 4096;

  /// @throws std::invalid_argument when @p shape is not valid.
  LoopView(LoopShape shape, JoinedSink on_joined = {}, CycleSink on_cycle = {});

  void Add(const neurodmc::Measurement& m);
  void Add(const neurodmc::Disturbance& d);
  void Add(const neurodmc::SetPoint& p);
  void Add(const neurodmc::ControlAction& c);
  void Add(const neurodmc::ControllerStatus& s);
  /// The end of the run: hands on every pending sample.
  void Finish();

  /// Whether no sample with a sequence number ≤ @p sequence_number is still pending.
  bool JoinedThrough(std::uint64_t sequence_number) const;
  std::size_t pending() const { return rows_.size(); }
  const std::vector<CycleResult>& cycles() const { return cycles_; }
  const LoopCounters& counters() const { return counters_; }
  const LatestValues& latest() const { return latest_; }
  const LoopShape& shape() const { return shape_; }

 private:
  struct Row {
    std::optional<neurodmc::Measurement> measurement;
    std::optional<neurodmc::ControllerStatus> status;
    std::optional<neurodmc::ControlAction> control;
    std::optional<neurodmc::Disturbance> disturbance;
    Eigen::VectorXd set_point_topic;  // the SetPoint in force when the row began
  };
  // A counter of the controller that restarts from zero when the controller does.
  struct RestartingCounter {
    std::uint64_t before_restarts = 0, current = 0;
    void Update(std::uint64_t value);
    std::uint64_t total() const { return before_restarts + current; }
  };

  // The row of sample k, or nullptr when k was handed on already (counted as stale).
  Row* RowFor(std::uint64_t k);
  bool IsFinal(std::uint64_t k, const Row& row) const;
  void Drain(bool finishing);
  void Emit(std::uint64_t k, const Row& row);
  // Counts the learning warnings of sample k's status (once per joined sample).
  void CountWarnings(const neurodmc::ControllerStatus& s);

  LoopShape shape_;
  JoinedSink on_joined_;
  CycleSink on_cycle_;
  std::map<std::uint64_t, Row> rows_;
  std::optional<std::uint64_t> last_emitted_;
  // The largest sequence number seen per topic (see the class comment for which items count).
  std::optional<std::uint64_t> max_measurement_, max_status_, max_control_, max_disturbance_;
  std::optional<std::uint64_t> max_any_measurement_;  // valid or not, for counters_.samples
  Eigen::VectorXd set_point_topic_;
  metrics::CycleAccumulator accumulator_;
  std::optional<std::uint64_t> accumulating_cycle_;  // 0-based index of the cycle being summed
  std::vector<CycleResult> cycles_;
  LoopCounters counters_;
  RestartingCounter rejected_, late_, held_, overridden_, constrained_, qp_failures_, guarded_,
      rollbacks_;
  LatestValues latest_;
};

}  // namespace neurodmc::monitor
