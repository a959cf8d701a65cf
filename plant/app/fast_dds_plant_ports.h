#pragma once

#include <Eigen/Core>
#include <chrono>
#include <optional>
#include <string>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/types.h"
#include "plant/app/answering_controllers.h"
#include "plant/app/control_mailbox.h"
#include "plant/app/plant_ports.h"
#include "plant/app/sample_writers.h"

namespace neurodmc::plant {

/// Offers a control from the wire to the loop's mailbox, as the control reader's listener
/// does: one of another loop is ignored (none). The fuzzers (tests/fuzz) go through here too.
std::optional<ControlHold::Verdict> OfferControl(const neurodmc::ControlAction& action,
                                                 const std::string& loop_id,
                                                 ControlMailbox* mailbox, RunTime arrival);

/// A PlantRunner's ports on Fast DDS: SampleWriters out, and a ControlAction reader whose
/// listener puts the loop's controls into a ControlMailbox (the listener thread puts, the
/// runner's thread waits).
class FastDdsPlantPorts final : public PlantPorts {
 public:
  /// @p initial_u: the absolute MVs held until the first control comes.
  /// @throws std::runtime_error when Fast DDS refuses an entity.
  FastDdsPlantPorts(const dds::Participant& participant, std::string loop_id,
                    Eigen::VectorXd initial_u);

  bool PublishSetPoint(const PlantSample& sample) override {
    return writers_.PublishSetPoint(sample);
  }
  bool WaitSetPointAcknowledged(std::chrono::nanoseconds timeout) override {
    return writers_.WaitSetPointAcknowledged(timeout);
  }
  bool PublishSample(const PlantSample& sample) override { return writers_.PublishSample(sample); }
  bool WaitForAnswer(const PlantSample& sample, RunTime deadline) override {
    return mailbox_.WaitUntil(sample.sequence_number, deadline);
  }
  bool TakeHeldControl(std::uint64_t sequence_number, Eigen::VectorXd* u) override {
    return mailbox_.Take(sequence_number, u);
  }
  bool AnnounceEnd() override { return writers_.AnnounceEnd(); }

  /// Whether @p sample_readers read the samples, @p setpoint_readers the set points, and a
  /// controller's writer is matched to the control reader, now.
  bool Matched(int sample_readers, int setpoint_readers) const;
  /// Waits for Matched(...) until @p deadline. Returns whether it came.
  bool WaitForPeers(RunTime deadline, int sample_readers, int setpoint_readers = 0) const;

  SampleWriters& writers() { return writers_; }
  const SampleWriters& writers() const { return writers_; }
  const ControlMailbox& mailbox() const { return mailbox_; }

 private:
  const std::string loop_id_;
  ControlMailbox mailbox_;
  AnsweringControllers controllers_;
  // The reader before the writers: the peer should know it before it answers (a VOLATILE
  // answer written before the peer's writer matched it would be lost).
  dds::TypedReader<neurodmc::ControlAction> control_reader_;
  SampleWriters writers_;
};

}  // namespace neurodmc::plant
