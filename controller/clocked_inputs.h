#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "controller/rejection.h"

namespace neurodmc::controller {

/// The newest sample of one signal, and when it arrived (controller's clock, seconds).
struct LatestSample {
  std::uint64_t sequence_number = 0;
  double sample_time = 0.0;
  Eigen::VectorXd values;
  double arrived_s = 0.0;
};

/// Clocked mode's inputs: the controller runs on its own period and each tick uses the newest
/// measurement and the newest disturbance, provided neither is older than its age limit. They
/// may come at any rate, from different processes, with unrelated sequence numbers.
/// Not thread-safe: the caller serialises.
class ClockedInputs {
 public:
  /// Ages in seconds, > 0. A loop without disturbances ignores the disturbance limit.
  ClockedInputs(int num_outputs, int num_disturbances, double max_measurement_age_s,
                double max_disturbance_age_s);

  /// Keeps the sample when it is well formed and not older than the one kept; returns the
  /// reason it was not kept otherwise (never kDuplicate: a re-sent sample just refreshes).
  Rejection OnMeasurement(std::uint64_t sequence_number, double sample_time,
                          const Eigen::Ref<const Eigen::VectorXd>& values, double now_s);
  Rejection OnDisturbance(std::uint64_t sequence_number,
                          const Eigen::Ref<const Eigen::VectorXd>& values, double now_s);

  /// Whether a tick at @p now_s may step: kNone, kMissing (nothing yet) or kStale.
  Rejection Check(double now_s) const;

  int num_outputs() const { return ny_; }
  int num_disturbances() const { return nd_; }
  const std::optional<LatestSample>& measurement() const { return measurement_; }
  const std::optional<LatestSample>& disturbance() const { return disturbance_; }

 private:
  static Rejection Keep(std::uint64_t sequence_number, double sample_time,
                        const Eigen::Ref<const Eigen::VectorXd>& values, double now_s, int size,
                        std::optional<LatestSample>* slot);

  int ny_, nd_;
  double max_measurement_age_s_, max_disturbance_age_s_;
  std::optional<LatestSample> measurement_;
  std::optional<LatestSample> disturbance_;
};

}  // namespace neurodmc::controller
