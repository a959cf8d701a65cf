#pragma once

#include <Eigen/Core>

#include "plant/app/plant_sample.h"
#include "plant/app/sample_source.h"

namespace neurodmc::bench {

/// The samples of the bare ping-pong with neurodmc-bench-echo: sample k carries the loop's
/// latest measurement and disturbance (so the messages have the loop's sizes), no set
/// point, and nothing is simulated.
class EchoSource final : public plant::SampleSource {
 public:
  /// @p latest: the loop's last sample (its runner's), read at every Fill; until it holds a
  /// measurement, @p initial's values are sent. @p latest must outlive the source.
  EchoSource(const plant::PlantSample& latest, plant::PlantSample initial, long samples,
             double sample_time);

  plant::SourceShape shape() const override;
  void Fill(long k, plant::PlantSample* sample) override;
  plant::AdvanceStatus Apply(long, const Eigen::VectorXd&) override {
    return plant::AdvanceStatus::kOk;
  }
  double TickSeconds(long) const override { return 0.0; }  // lockstep only

 private:
  const plant::PlantSample& latest_;
  const plant::PlantSample initial_;
  const long samples_;
  const double sample_time_;
};

}  // namespace neurodmc::bench
