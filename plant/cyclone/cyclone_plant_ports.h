#pragma once

#include <Eigen/Core>
#include <chrono>
#include <string>

#include "plant/app/control_hold.h"
#include "plant/app/plant_ports.h"
#include "plant/cyclone/cyclone_entities.h"

namespace neurodmc::cyclone {

/// A PlantRunner's ports on Cyclone DDS. One thread: the controls are taken from the
/// reader's waitset while the runner waits (there is no listener to hand them over from),
/// so a plain ControlHold is enough.
class CyclonePlantPorts final : public plant::PlantPorts {
 public:
  /// @p initial_u: the absolute MVs held until the first control comes.
  /// @throws std::runtime_error when Cyclone refuses an entity.
  CyclonePlantPorts(const Participant& participant, std::string loop_id, int num_outputs,
                    int num_disturbances, Eigen::VectorXd initial_u);

  bool PublishSetPoint(const plant::PlantSample& sample) override;
  bool WaitSetPointAcknowledged(std::chrono::nanoseconds timeout) override {
    return setpoint_writer_.WaitForAcknowledgments(timeout);
  }
  bool PublishSample(const plant::PlantSample& sample) override;
  bool WaitForAnswer(const plant::PlantSample& sample, plant::RunTime deadline) override;
  bool TakeHeldControl(std::uint64_t sequence_number, Eigen::VectorXd* u) override;
  bool AnnounceEnd() override;

  /// Waits until the measurement and disturbance writers have @p readers readers and a
  /// controller's writer is matched, at most until @p deadline.
  bool WaitForPeers(plant::RunTime deadline, int readers) const;
  /// The match counts, for a diagnosis: measurement, disturbance, control.
  std::string DescribeMatches() const;
  bool WaitSamplesAcknowledged(std::chrono::nanoseconds timeout) const {
    return measurement_writer_.WaitForAcknowledgments(timeout);
  }
  const plant::ControlHold& hold() const { return hold_; }

 private:
  // Takes every control waiting, offering those of our loop to the hold.
  void Drain();

  const std::string loop_id_;
  Writer<neurodmc_Measurement> measurement_writer_;
  Writer<neurodmc_Disturbance> disturbance_writer_;
  Writer<neurodmc_SetPoint> setpoint_writer_;
  Reader<neurodmc_ControlAction> control_reader_;
  plant::ControlHold hold_;
  // The buffers the samples lend their sequences from; sized once, so the lent pointers stay.
  Eigen::VectorXd y_wire_, d_wire_, r_wire_, u_wire_;  // u_wire_: the readback
  neurodmc_Measurement measurement_{};
  neurodmc_Disturbance disturbance_{};
  neurodmc_SetPoint setpoint_{};
};

}  // namespace neurodmc::cyclone
