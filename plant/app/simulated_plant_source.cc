#include "plant/app/simulated_plant_source.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace neurodmc::plant {

SimulatedPlantSource::SimulatedPlantSource(Plant& plant, RunSchedule& schedule, SteadyState steady,
                                           SimulatedRun run, MeasurementNoise* noise,
                                           const SensorFaults* faults)
    : plant_(plant),
      schedule_(schedule),
      steady_(std::move(steady)),
      run_(run),
      noise_(noise),
      faults_(faults),
      d_(Eigen::VectorXd::Zero(plant.num_disturbances())) {
  if (steady_.outputs.size() != plant.num_outputs() ||
      steady_.inputs.size() != plant.num_inputs() ||
      steady_.disturbances.size() != plant.num_disturbances()) {
    throw std::invalid_argument(
        "the steady state must fit the plant: outputs " + std::to_string(steady_.outputs.size()) +
        " of " + std::to_string(plant.num_outputs()) + ", inputs " +
        std::to_string(steady_.inputs.size()) + " of " + std::to_string(plant.num_inputs()) +
        ", disturbances " + std::to_string(steady_.disturbances.size()) + " of " +
        std::to_string(plant.num_disturbances()));
  }
  if (run_.substeps < 1) {
    throw std::invalid_argument("substeps must be positive, not " + std::to_string(run_.substeps));
  }
}

SourceShape SimulatedPlantSource::shape() const {
  return {run_.samples * run_.substeps, schedule_.cycle_samples() * run_.substeps,
          plant_.num_outputs(), plant_.num_inputs(), plant_.sample_time()};
}

void SimulatedPlantSource::Fill(long k, PlantSample* sample) {
  const long scheduled = k / run_.substeps;  // the schedule's sample this publication is in
  const int cycle_samples = schedule_.cycle_samples();
  const SignalSchedule& now = schedule_.Cycle(static_cast<int>(scheduled / cycle_samples));
  const int row = static_cast<int>(scheduled % cycle_samples);
  sample->sequence_number = static_cast<std::uint64_t>(k);
  sample->sample_time = static_cast<double>(k) * plant_.sample_time();
  sample->output_deviation = plant_.output();
  sample->setpoint_deviation = now.setpoint.row(row).transpose();
  d_ = now.disturbance.row(row).transpose();
  sample->measurement = steady_.outputs + plant_.output();
  if (noise_ != nullptr) sample->measurement = noise_->Add(sample->measurement);
  if (faults_ != nullptr) faults_->Apply(k, &sample->measurement);
  sample->disturbance = steady_.disturbances + d_;
  sample->setpoint = steady_.outputs + sample->setpoint_deviation;
  sample->control_due = run_.substeps == 1;  // between the controller's samples none is due
  sample->status_answers = false;
}

AdvanceStatus SimulatedPlantSource::Apply(long, const Eigen::VectorXd& u) {
  return plant_.Advance(u - steady_.inputs, d_);
}

}  // namespace neurodmc::plant
