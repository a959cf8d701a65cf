#pragma once

#include <Eigen/Core>

#include "plant/app/plant_sample.h"
#include "plant/plant.h"

namespace neurodmc::plant {

/// The size of a run, and what its ISE is over.
struct SourceShape {
  long samples = 0;        ///< publications in the run
  int cycle_length = 0;    ///< publications per cycle of the ISE; 0: no ISE
  int num_outputs = 0;     ///< CVs (the ISE's length)
  int num_inputs = 0;      ///< MVs
  double sample_time = 0;  ///< plant time between publications (the T of the ISE)
};

/// Where a PlantRunner's samples come from, and where its controls go: a simulator on a
/// schedule (SimulatedPlantSource), or a recording played back (neurodmc-replay).
class SampleSource {
 public:
  virtual ~SampleSource() = default;
  virtual SourceShape shape() const = 0;
  /// Fills sample k before it is published; called once for each k, in order.
  virtual void Fill(long k, PlantSample* sample) = 0;
  /// The absolute u in force from sample k's tick on: advances to sample k + 1.
  [[nodiscard]] virtual AdvanceStatus Apply(long k, const Eigen::VectorXd& u) = 0;
  /// Real time: seconds of wall clock from the answer to sample 0 to sample k's tick, when
  /// its control is applied and sample k + 1 is published. Non-decreasing in k.
  virtual double TickSeconds(long k) const = 0;
  /// Whether Fill() gives the readback (PlantSample::applied_u) itself, as a recording does;
  /// otherwise the runner publishes what it applied.
  virtual bool FillsAppliedU() const { return false; }
};

}  // namespace neurodmc::plant
