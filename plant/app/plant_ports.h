#pragma once

#include <Eigen/Core>
#include <chrono>
#include <cstdint>

#include "plant/app/plant_sample.h"
#include "plant/app/run_clock.h"

namespace neurodmc::plant {

/// What a PlantRunner needs of the transport: publish, wait for an answer, read the held
/// control. A Fast DDS, a Cyclone DDS and a test implementation exist; the runner knows none.
class PlantPorts {
 public:
  virtual ~PlantPorts() = default;

  /// Publishes sample.setpoint, in force from sample.sequence_number on. False: it failed.
  [[nodiscard]] virtual bool PublishSetPoint(const PlantSample& sample) = 0;
  /// Waits until every matched reader has acknowledged the set point, at most @p timeout.
  [[nodiscard]] virtual bool WaitSetPointAcknowledged(std::chrono::nanoseconds timeout) = 0;
  /// Publishes sample.disturbance (when it has one), then sample.measurement. False: a
  /// write failed.
  [[nodiscard]] virtual bool PublishSample(const PlantSample& sample) = 0;
  /// Waits until @p sample is answered (a control for it or a later sample is held; where
  /// sample.status_answers, a status for it will do), at most until @p deadline. Returns
  /// whether it is answered.
  virtual bool WaitForAnswer(const PlantSample& sample, RunTime deadline) = 0;
  /// Copies the absolute u held now into @p u; returns whether it answers sample
  /// @p sequence_number.
  virtual bool TakeHeldControl(std::uint64_t sequence_number, Eigen::VectorXd* u) = 0;
  /// Announces the end of the run, after every sample published (idl/README.md, "The end
  /// of a run"): disposes the loop's measurement and disturbance instances. False: it failed.
  [[nodiscard]] virtual bool AnnounceEnd() = 0;
};

}  // namespace neurodmc::plant
