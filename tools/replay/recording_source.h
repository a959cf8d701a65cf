#pragma once

#include <Eigen/Core>
#include <vector>

#include "plant/app/sample_source.h"
#include "tools/replay/recording.h"

namespace neurodmc::replay {

/// A recording as a PlantRunner's source: the recorded y, d and r of each sample, as they
/// were on the wire. Nothing is simulated, so applying a control does nothing (the controls
/// that come back are compared by the replay), and there is no ISE.
class RecordingSource final : public plant::SampleSource {
 public:
  /// @p offsets: real time, WallClockOffsets(recording, ...), when each sample is due after
  /// the first; empty in lockstep. The recording must outlive the source.
  /// @throws RecordingError for an empty recording or offsets of another length.
  RecordingSource(const Recording& recording, std::vector<double> offsets);

  plant::SourceShape shape() const override;
  void Fill(long k, plant::PlantSample* sample) override;
  plant::AdvanceStatus Apply(long, const Eigen::VectorXd&) override {
    return plant::AdvanceStatus::kOk;
  }
  /// Sample k's tick is when sample k + 1 is due (the last one's: its own time).
  double TickSeconds(long k) const override;
  /// The readback is the recording's, not what the replay "applies" (nothing).
  bool FillsAppliedU() const override { return true; }

 private:
  const Recording& recording_;
  const std::vector<double> offsets_;
  Eigen::VectorXd setpoint_;  // the recorded set point in force
};

}  // namespace neurodmc::replay
