#include "plant/cyclone/cyclone_plant_ports.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <utility>

#include "plant/cyclone/cyclone_wire.h"

namespace neurodmc::cyclone {

namespace {

// How long one wait on the waitset lasts at most: the runner looks at the stop request
// between waits, and a signal cannot wake a Cyclone waitset.
constexpr std::chrono::milliseconds kWaitSlice{100};

std::chrono::nanoseconds Left(plant::RunTime deadline) {
  return std::max(std::chrono::nanoseconds::zero(),
                  std::chrono::duration_cast<std::chrono::nanoseconds>(
                      deadline - std::chrono::steady_clock::now()));
}

}  // namespace

CyclonePlantPorts::CyclonePlantPorts(const Participant& participant, std::string loop_id,
                                     int num_outputs, int num_disturbances,
                                     Eigen::VectorXd initial_u)
    : loop_id_(std::move(loop_id)),
      measurement_writer_(participant),
      disturbance_writer_(participant),
      setpoint_writer_(participant),
      control_reader_(participant),
      hold_(std::move(initial_u)),
      y_wire_(Eigen::VectorXd::Zero(num_outputs)),
      d_wire_(Eigen::VectorXd::Zero(num_disturbances)),
      r_wire_(Eigen::VectorXd::Zero(num_outputs)),
      u_wire_(hold_.u()) {
  CopyBoundedString(loop_id_, measurement_.loop_id);
  CopyBoundedString(loop_id_, disturbance_.loop_id);
  CopyBoundedString(loop_id_, setpoint_.loop_id);
  measurement_.values = LendSequence(y_wire_);
  disturbance_.values = LendSequence(d_wire_);
  setpoint_.values = LendSequence(r_wire_);
  measurement_.applied_u = LendSequence(u_wire_);
}

bool CyclonePlantPorts::PublishSetPoint(const plant::PlantSample& sample) {
  if (sample.setpoint.size() != r_wire_.size()) return false;  // the lent buffer must stay
  r_wire_ = sample.setpoint;
  setpoint_.sample_time = sample.sample_time;
  if (setpoint_writer_.Write(setpoint_)) return true;
  spdlog::error("set point write failed: {}", setpoint_writer_.error());
  return false;
}

bool CyclonePlantPorts::PublishSample(const plant::PlantSample& sample) {
  if (sample.measurement.size() != y_wire_.size() || sample.disturbance.size() != d_wire_.size() ||
      (sample.applied_u.size() != 0 && sample.applied_u.size() != u_wire_.size())) {
    return false;
  }
  if (sample.applied_u.size() != 0) u_wire_ = sample.applied_u;
  // The readback's length: none (not known) or one per MV, in the lent buffer.
  measurement_.applied_u._length = static_cast<uint32_t>(sample.applied_u.size());
  d_wire_ = sample.disturbance;
  disturbance_.sequence_number = sample.sequence_number;
  disturbance_.sample_time = sample.sample_time;
  y_wire_ = sample.measurement;
  measurement_.sequence_number = sample.sequence_number;
  measurement_.sample_time = sample.sample_time;
  if (disturbance_writer_.Write(disturbance_) && measurement_writer_.Write(measurement_)) {
    return true;
  }
  spdlog::error("write failed: {}{}", disturbance_writer_.error(), measurement_writer_.error());
  return false;
}

bool CyclonePlantPorts::AnnounceEnd() {
  // The disturbance first, as every sample; the key (loop_id) is all dds_dispose reads.
  const bool disturbance = disturbance_writer_.Dispose(disturbance_);
  if (measurement_writer_.Dispose(measurement_) && disturbance) return true;
  spdlog::error("the end of the run was not announced: {}{}", disturbance_writer_.error(),
                measurement_writer_.error());
  return false;
}

bool CyclonePlantPorts::WaitForAnswer(const plant::PlantSample& sample, plant::RunTime deadline) {
  for (;;) {
    Drain();
    if (hold_.Answers(sample.sequence_number)) return true;
    const std::chrono::nanoseconds left = Left(deadline);
    if (left <= std::chrono::nanoseconds::zero()) return false;
    control_reader_.WaitForData(std::min<std::chrono::nanoseconds>(left, kWaitSlice));
  }
}

bool CyclonePlantPorts::TakeHeldControl(std::uint64_t sequence_number, Eigen::VectorXd* u) {
  Drain();  // the newest there is
  *u = hold_.u();
  return hold_.Answers(sequence_number);
}

bool CyclonePlantPorts::WaitForPeers(plant::RunTime deadline, int readers) const {
  return measurement_writer_.WaitForMatch(Left(deadline), readers) &&
         disturbance_writer_.WaitForMatch(Left(deadline), readers) &&
         control_reader_.WaitForMatch(Left(deadline), 1);
}

std::string CyclonePlantPorts::DescribeMatches() const {
  return "measurement " + std::to_string(measurement_writer_.matched_readers()) + ", disturbance " +
         std::to_string(disturbance_writer_.matched_readers()) + ", control " +
         std::to_string(control_reader_.matched_writers());
}

void CyclonePlantPorts::Drain() {
  control_reader_.Take([&](const neurodmc_ControlAction& action) {
    if (loop_id_ != action.loop_id) return;
    hold_.Put(action.sequence_number, ViewSequence(action.u));
  });
}

}  // namespace neurodmc::cyclone
