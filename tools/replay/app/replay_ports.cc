#include "tools/replay/app/replay_ports.h"

#include <algorithm>
#include <utility>

namespace neurodmc::replay {

ReplayPorts::ReplayPorts(const dds::Participant& participant, std::string loop_id)
    : loop_id_(std::move(loop_id)), writers_(participant, loop_id_) {
  dds::ReaderOptions<neurodmc::ControlAction> on_control;
  on_control.on_sample = [this](const neurodmc::ControlAction& action, const auto&) {
    if (action.loop_id() == loop_id_) inbox_.PutControl(action.sequence_number(), action.u());
  };
  dds::ReaderOptions<neurodmc::ControllerStatus> on_status;
  on_status.on_sample = [this](const neurodmc::ControllerStatus& status, const auto&) {
    if (status.loop_id() == loop_id_) inbox_.PutStatus(status.sequence_number());
  };
  control_reader_.emplace(participant, std::move(on_control));
  status_reader_.emplace(participant, std::move(on_status));
}

bool ReplayPorts::WaitForPeers(plant::RunTime deadline, int sample_readers) const {
  if (!writers_.WaitForReaders(deadline, sample_readers, 1)) return false;
  const auto left =
      std::max(plant::RunTime::duration::zero(), deadline - std::chrono::steady_clock::now());
  return control_reader_->WaitForMatch(std::chrono::duration_cast<std::chrono::nanoseconds>(left),
                                       1);
}

}  // namespace neurodmc::replay
