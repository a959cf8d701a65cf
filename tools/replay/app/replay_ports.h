#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/types.h"
#include "plant/app/plant_ports.h"
#include "plant/app/sample_writers.h"
#include "tools/replay/replay_inbox.h"

namespace neurodmc::replay {

/// A PlantRunner's ports for neurodmc-replay on Fast DDS: the plant's SampleWriters out;
/// back, the loop's ControlActions and ControllerStatuses into a ReplayInbox.
class ReplayPorts final : public plant::PlantPorts {
 public:
  /// @throws std::runtime_error when Fast DDS refuses an entity.
  ReplayPorts(const dds::Participant& participant, std::string loop_id);

  bool PublishSetPoint(const plant::PlantSample& sample) override {
    return writers_.PublishSetPoint(sample);
  }
  bool WaitSetPointAcknowledged(std::chrono::nanoseconds timeout) override {
    return writers_.WaitSetPointAcknowledged(timeout);
  }
  bool PublishSample(const plant::PlantSample& sample) override {
    return writers_.PublishSample(sample);
  }
  bool WaitForAnswer(const plant::PlantSample& sample, plant::RunTime deadline) override {
    return inbox_.WaitForAnswer(sample.sequence_number, sample.status_answers, deadline);
  }
  /// Nothing is held (nothing is simulated): whether a control answered the sample.
  bool TakeHeldControl(std::uint64_t sequence_number, Eigen::VectorXd*) override {
    return inbox_.Answered(sequence_number, false);
  }
  bool AnnounceEnd() override { return writers_.AnnounceEnd(); }

  /// Waits until @p sample_readers read the samples, a reader the set points, and a
  /// controller's writer is matched to the control reader, at most until @p deadline.
  bool WaitForPeers(plant::RunTime deadline, int sample_readers) const;

  plant::SampleWriters& writers() { return writers_; }
  ReplayInbox& inbox() { return inbox_; }
  const ReplayInbox& inbox() const { return inbox_; }

 private:
  const std::string loop_id_;
  ReplayInbox inbox_;
  plant::SampleWriters writers_;
  std::optional<dds::TypedReader<neurodmc::ControlAction>> control_reader_;
  std::optional<dds::TypedReader<neurodmc::ControllerStatus>> status_reader_;
};

}  // namespace neurodmc::replay
