#pragma once

#include <chrono>
#include <string>

#include "idl/participant.h"
#include "idl/typed_writer.h"
#include "idl/types.h"
#include "plant/app/plant_sample.h"
#include "plant/app/run_clock.h"

namespace neurodmc::plant {

/// The Fast DDS writers of one loop's plant side: SetPoint, Disturbance, Measurement, with
/// the messages they reuse (so that a run allocates once). What neurodmc-plant, the loop
/// benchmark and neurodmc-replay publish through.
class SampleWriters {
 public:
  /// @throws std::runtime_error when Fast DDS refuses an entity.
  SampleWriters(const dds::Participant& participant, const std::string& loop_id);

  [[nodiscard]] bool PublishSetPoint(const PlantSample& sample);
  [[nodiscard]] bool WaitSetPointAcknowledged(std::chrono::nanoseconds timeout);
  /// The disturbance (when the sample has one), then the measurement.
  [[nodiscard]] bool PublishSample(const PlantSample& sample);
  /// Disposes the loop's measurement and disturbance instances: the end of the run.
  [[nodiscard]] bool AnnounceEnd();
  /// Waits until every reader has acknowledged every measurement, at most @p timeout.
  [[nodiscard]] bool WaitSamplesAcknowledged(std::chrono::nanoseconds timeout);

  /// Whether the measurement and disturbance writers have @p sample_readers readers and the
  /// set point writer @p setpoint_readers, now.
  bool Matched(int sample_readers, int setpoint_readers) const;
  /// Waits for Matched(...) until @p deadline. Returns whether it came.
  bool WaitForReaders(RunTime deadline, int sample_readers, int setpoint_readers) const;

  /// Waits until no new measurement reader has matched for @p quiet, at most until
  /// @p deadline: discovery is not symmetric, and a reader started before this process (a
  /// monitor) may be matched a moment after the one it waited for. Returns the readers.
  int SettleReaders(std::chrono::nanoseconds quiet, RunTime deadline) const;

  /// When the measurement of the last sample published was first written (just before the
  /// write): where a round trip starts.
  RunTime first_offer_time() const { return first_offer_time_; }

 private:
  dds::TypedWriter<neurodmc::Measurement> measurement_writer_;
  dds::TypedWriter<neurodmc::Disturbance> disturbance_writer_;
  dds::TypedWriter<neurodmc::SetPoint> setpoint_writer_;
  neurodmc::Measurement measurement_;
  neurodmc::Disturbance disturbance_;
  neurodmc::SetPoint setpoint_;
  RunTime first_offer_time_{};
};

}  // namespace neurodmc::plant
