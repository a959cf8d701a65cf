#include "plant/app/fast_dds_plant_ports.h"

#include <algorithm>
#include <utility>

#include "idl/wire_vector.h"

namespace neurodmc::plant {

namespace {

dds::ReaderOptions<neurodmc::ControlAction> ControlOptions(const std::string& loop_id,
                                                           ControlMailbox* mailbox) {
  dds::ReaderOptions<neurodmc::ControlAction> options;
  options.on_sample = [&loop_id, mailbox](const neurodmc::ControlAction& action, const auto&) {
    const RunTime arrival = std::chrono::steady_clock::now();  // first, before any other work
    if (action.loop_id() == loop_id) {
      mailbox->Put(action.sequence_number(), dds::FromWire(action.u()), arrival);
    }
  };
  return options;
}

}  // namespace

FastDdsPlantPorts::FastDdsPlantPorts(const dds::Participant& participant, std::string loop_id,
                                     Eigen::VectorXd initial_u)
    : loop_id_(std::move(loop_id)),
      mailbox_(std::move(initial_u)),
      control_reader_(participant, ControlOptions(loop_id_, &mailbox_)),
      writers_(participant, loop_id_) {}

bool FastDdsPlantPorts::Matched(int sample_readers, int setpoint_readers) const {
  return writers_.Matched(sample_readers, setpoint_readers) &&
         control_reader_.matched_writers() >= 1;
}

bool FastDdsPlantPorts::WaitForPeers(RunTime deadline, int sample_readers,
                                     int setpoint_readers) const {
  if (!writers_.WaitForReaders(deadline, sample_readers, setpoint_readers)) return false;
  const auto left =
      std::max(RunTime::duration::zero(), deadline - std::chrono::steady_clock::now());
  return control_reader_.WaitForMatch(std::chrono::duration_cast<std::chrono::nanoseconds>(left),
                                      1);
}

}  // namespace neurodmc::plant
