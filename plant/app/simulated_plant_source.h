#pragma once

#include <Eigen/Core>

#include "plant/app/measurement_noise.h"
#include "plant/app/run_schedule.h"
#include "plant/app/sample_source.h"
#include "plant/app/sensor_faults.h"
#include "plant/plant.h"

namespace neurodmc::plant {

/// The operating point a simulated plant's wire values are taken from: the simulator works
/// in deviations from it, the wire carries absolute engineering values (steady + deviation).
struct SteadyState {
  Eigen::VectorXd outputs;       ///< y at the steady state, one per CV
  Eigen::VectorXd inputs;        ///< u at the steady state, one per MV
  Eigen::VectorXd disturbances;  ///< d at the steady state, one per disturbance
};

/// How a simulated run is laid out.
struct SimulatedRun {
  long samples = 0;  ///< samples of the schedule to run
  /// Publications per sample of the schedule (a plant that publishes faster than its
  /// controller's period): the simulator must advance by sample_time / substeps.
  int substeps = 1;
  double tick_seconds = 0.0;  ///< real time: wall-clock seconds per publication
};

/// A simulator (Plant::Advance) driven by the run's schedule (d(k), r(k)): the source of
/// neurodmc-plant, neurodmc-cyclone-plant and the loop benchmark.
class SimulatedPlantSource final : public SampleSource {
 public:
  /// The plant, the schedule, the noise and the sensor faults (null: none) must outlive the
  /// source.
  /// @throws std::invalid_argument for sizes that do not fit the plant.
  SimulatedPlantSource(Plant& plant, RunSchedule& schedule, SteadyState steady, SimulatedRun run,
                       MeasurementNoise* noise = nullptr, const SensorFaults* faults = nullptr);

  SourceShape shape() const override;
  void Fill(long k, PlantSample* sample) override;
  AdvanceStatus Apply(long k, const Eigen::VectorXd& u) override;
  double TickSeconds(long k) const override { return static_cast<double>(k) * run_.tick_seconds; }

 private:
  Plant& plant_;
  RunSchedule& schedule_;
  const SteadyState steady_;
  const SimulatedRun run_;
  MeasurementNoise* noise_;
  const SensorFaults* faults_;
  Eigen::VectorXd d_;  // the deviation of sample k's disturbance, held over its Advance
};

}  // namespace neurodmc::plant
