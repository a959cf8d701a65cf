#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "controller/neural_dmc.h"

namespace neurodmc::controller {

/// Why a measurement was not used. Such a sample never reaches the DMC or the learner.
enum class Rejection {
  kNone,
  kWrongLength,  ///< not one value per CV (or per disturbance)
  kNonFinite,    ///< a NaN or an infinity
  kDuplicate,    ///< a sequence number already used
  kOutOfOrder,   ///< a sequence number older than the last one used
  kSuperseded,   ///< a newer measurement came before this one's disturbance
};
const char* ToString(Rejection rejection);

/// What the node decided for one measurement.
struct NodeOutput {
  std::uint64_t sequence_number = 0;
  double sample_time = 0.0;
  bool publish_control = false;  ///< false for duplicates and out-of-order samples
  bool stepped = false;          ///< the DMC (and the learner) ran
  Rejection rejection = Rejection::kNone;
  const ControlAction* action = nullptr;  ///< valid until the next call
  const Eigen::VectorXd* setpoint = nullptr;  ///< the set point the step used
};

/// Counters every status reports.
struct NodeCounters {
  std::uint64_t samples = 0;   ///< measurements that were stepped
  std::uint64_t rejected = 0;  ///< measurements that were not
};

/// The controller process's logic without the transport: pairs each measurement with the
/// disturbance of the same sequence number, rejects what it cannot use, runs the
/// DMC + network, and holds the MVs when it must. Not thread-safe: the shell serialises.
class ControllerNode {
 public:
  ControllerNode(NeuralDmc controller, bool learning);

  /// The latest set point; false (and ignored) on a wrong length or a non-finite value.
  bool OnSetPoint(const Eigen::Ref<const Eigen::VectorXd>& values);

  /// Disturbance k. Returns a step when measurement k was waiting for it.
  std::optional<NodeOutput> OnDisturbance(std::uint64_t sequence_number,
                                          const Eigen::Ref<const Eigen::VectorXd>& values);

  /// Measurement k. Returns a step (or a rejection) unless it waits for disturbance k.
  std::optional<NodeOutput> OnMeasurement(std::uint64_t sequence_number, double sample_time,
                                          const Eigen::Ref<const Eigen::VectorXd>& values);

  void set_learning(bool learning) { learning_ = learning; }
  bool learning() const { return learning_; }
  /// In manual the MVs are held and the DMC does not run.
  void set_auto(bool automatic) { auto_ = automatic; }
  bool automatic() const { return auto_; }

  const NodeCounters& counters() const { return counters_; }
  const NeuralDmc& controller() const { return controller_; }
  NeuralDmc& mutable_controller() { return controller_; }
  const ControlAction& last_action() const { return action_; }

 private:
  NodeOutput Step(std::uint64_t sequence_number, double sample_time);
  NodeOutput Reject(std::uint64_t sequence_number, double sample_time, Rejection why,
                    bool publish_control);

  NeuralDmc controller_;
  bool learning_;
  bool auto_ = true;
  int ny_, nu_, nd_;
  Eigen::VectorXd setpoint_;
  Eigen::VectorXd measurement_;
  Eigen::VectorXd disturbance_;
  std::optional<std::uint64_t> disturbance_sequence_;
  std::optional<std::uint64_t> pending_measurement_;
  std::optional<std::pair<std::uint64_t, Rejection>> bad_disturbance_;
  double pending_sample_time_ = 0.0;
  std::optional<std::uint64_t> last_used_;
  ControlAction action_;
  NodeCounters counters_;
};

}  // namespace neurodmc::controller
