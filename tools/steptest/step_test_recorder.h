#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "controller/step_response_identification.h"
#include "controller/step_test_plan.h"

namespace neurodmc::steptest {

/// Pairs what the plant publishes with the plan, by sequence number: the first measurement
/// seen is sample 0 of the test (so a plant that has run before is joined where it is), the
/// control answering sequence s is the plan's u(s − first). Not thread-safe: the shell
/// serialises the calls. No DDS here, so it is tested without a participant.
class StepTestRecorder {
 public:
  /// @throws std::invalid_argument on a non-positive size or sample time.
  StepTestRecorder(const controller::StepTestPlan& plan, int num_outputs, int num_disturbances,
                   double sample_time);

  /// What to answer a measurement with.
  struct Answer {
    long index = 0;     ///< sample of the plan (≥ total_samples() once the test is over)
    Eigen::VectorXd u;  ///< absolute MVs: the plan's, or the base after the end
  };
  enum class Refusal { kNone, kWrongSize, kNotFinite, kBeforeStart };

  /// Records y(k) (a repeat of a recorded sample changes nothing) and returns the control
  /// to send; nothing, with the reason, for a malformed sample or one before the start.
  /// @p source_time: when the plant wrote it (seconds on the clock of OnControlWritten),
  /// NaN if unknown; see Record().
  std::optional<Answer> OnMeasurement(std::uint64_t sequence,
                                      const Eigen::Ref<const Eigen::VectorXd>& values,
                                      Refusal* refusal = nullptr,
                                      double source_time = std::nan(""));
  /// The readback of sequence @p sequence (Measurement.applied_u): the absolute MVs the plant
  /// applied from the sample before it to this one. Where it came, the record holds it
  /// instead of what the timing says (see Record()). One of the wrong size or not finite is
  /// ignored (returns false).
  bool OnReadback(std::uint64_t sequence, const Eigen::Ref<const Eigen::VectorXd>& applied_u);
  /// The control answering plan sample @p index left at @p time (seconds).
  void OnControlWritten(long index, double time);
  /// Records d(k); a disturbance may come before or after its measurement. Returns false
  /// for a malformed one.
  bool OnDisturbance(std::uint64_t sequence, const Eigen::Ref<const Eigen::VectorXd>& values);

  /// Every sample of the plan has its measurement and its disturbance.
  bool complete() const;
  long measurements() const { return measurements_; }
  long disturbances() const { return disturbances_; }
  std::optional<std::uint64_t> first_sequence() const { return first_; }
  int total_samples() const { return plan_.total_samples(); }

  /// The record for the identification: over [k, k+1) the MVs the plant applied, from the
  /// readback of sample k+1 where it came. Without one: a real-time plant that has no control
  /// for sample k when it advances holds the last one it has, so a control written after the
  /// plant wrote measurement k+1 (it writes it just after advancing) was late, and the record
  /// holds the MVs the plant really applied. Either way a sample whose applied MVs are not the
  /// plan's counts in @p late. In lockstep none can be late.
  /// @throws std::logic_error when not complete().
  controller::StepTestRecord Record(long* late = nullptr) const;

 private:
  bool StoreDisturbance(long index, const Eigen::Ref<const Eigen::VectorXd>& values);

  const controller::StepTestPlan& plan_;
  double sample_time_;
  std::optional<std::uint64_t> first_;
  Eigen::MatrixXd outputs_, disturbances_values_;
  Eigen::MatrixXd applied_;  // row k: the readback of [k, k+1)
  std::vector<bool> have_output_, have_disturbance_, have_applied_;
  std::vector<double> written_, stamped_;  // control write time, measurement source time
  long measurements_ = 0;
  long disturbances_ = 0;
  // Disturbances that came before the first measurement fixed sample 0 (bounded).
  std::map<std::uint64_t, Eigen::VectorXd> early_disturbances_;
};

}  // namespace neurodmc::steptest
