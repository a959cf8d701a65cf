#include "plant/app/fast_dds_plant_ports.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <utility>

#include "idl/wire_vector.h"
#include "idl/writer_id.h"

namespace neurodmc::plant {

namespace {

dds::ReaderOptions<neurodmc::ControlAction> ControlOptions(const std::string& loop_id,
                                                           ControlMailbox* mailbox,
                                                           AnsweringControllers* controllers) {
  dds::ReaderOptions<neurodmc::ControlAction> options;
  options.on_sample = [&loop_id, mailbox, controllers](
                          const neurodmc::ControlAction& action,
                          const eprosima::fastdds::dds::SampleInfo& info) {
    const RunTime arrival = std::chrono::steady_clock::now();  // first, before any other work
    if (!OfferControl(action, loop_id, mailbox, arrival)) return;
    if (controllers->Note(info.publication_handle)) {
      // A hot standby that takes over is a second writer too: the controllers' statuses
      // (drive_term) tell the two apart, and the monitor says which; here, only a warning.
      spdlog::warn(
          "loop '{}': controls from a second controller (writers {} and {}, from sample {}): a "
          "hot standby taking over, or two controllers on the loop (then stop one of them, or "
          "start it with --standby); the first control of each sample is applied",
          loop_id, dds::WriterId(*controllers->first()), dds::WriterId(info.publication_handle),
          action.sequence_number());
    }
  };
  return options;
}

}  // namespace

std::optional<ControlHold::Verdict> OfferControl(const neurodmc::ControlAction& action,
                                                 const std::string& loop_id,
                                                 ControlMailbox* mailbox, RunTime arrival) {
  if (action.loop_id() != loop_id) return std::nullopt;
  return mailbox->Put(action.sequence_number(), dds::FromWire(action.u()), arrival);
}

FastDdsPlantPorts::FastDdsPlantPorts(const dds::Participant& participant, std::string loop_id,
                                     Eigen::VectorXd initial_u)
    : loop_id_(std::move(loop_id)),
      mailbox_(std::move(initial_u)),
      control_reader_(participant, ControlOptions(loop_id_, &mailbox_, &controllers_)),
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
