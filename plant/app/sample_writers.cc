#include "plant/app/sample_writers.h"

#include <thread>

#include "idl/wire_vector.h"

namespace neurodmc::plant {

namespace {

std::chrono::nanoseconds Left(RunTime deadline) {
  const auto left = deadline - std::chrono::steady_clock::now();
  return std::max(std::chrono::nanoseconds::zero(),
                  std::chrono::duration_cast<std::chrono::nanoseconds>(left));
}

}  // namespace

SampleWriters::SampleWriters(const dds::Participant& participant, const std::string& loop_id)
    : measurement_writer_(participant),
      disturbance_writer_(participant),
      setpoint_writer_(participant) {
  measurement_.loop_id(loop_id);
  disturbance_.loop_id(loop_id);
  setpoint_.loop_id(loop_id);
}

bool SampleWriters::PublishSetPoint(const PlantSample& sample) {
  setpoint_.sample_time(sample.sample_time);
  dds::ToWire(sample.setpoint, &setpoint_.values());
  return setpoint_writer_.Write(setpoint_);
}

bool SampleWriters::WaitSetPointAcknowledged(std::chrono::nanoseconds timeout) {
  return setpoint_writer_.WaitForAcknowledgments(timeout);
}

bool SampleWriters::PublishSample(const PlantSample& sample) {
  const bool again =
      measurement_.sequence_number() == sample.sequence_number && first_offer_time_ != RunTime{};
  if (sample.disturbance.size() > 0) {
    disturbance_.sequence_number(sample.sequence_number);
    disturbance_.sample_time(sample.sample_time);
    dds::ToWire(sample.disturbance, &disturbance_.values());
    if (!disturbance_writer_.Write(disturbance_)) return false;
  }
  measurement_.sequence_number(sample.sequence_number);
  measurement_.sample_time(sample.sample_time);
  dds::ToWire(sample.measurement, &measurement_.values());
  dds::ToWire(sample.applied_u, &measurement_.applied_u());
  if (!again) first_offer_time_ = std::chrono::steady_clock::now();
  return measurement_writer_.Write(measurement_);
}

bool SampleWriters::AnnounceEnd() {
  // The disturbance first, as every sample: a reader that sees the measurement's end has
  // every disturbance.
  const bool disturbance = disturbance_writer_.Dispose(disturbance_);
  return measurement_writer_.Dispose(measurement_) && disturbance;
}

bool SampleWriters::WaitSamplesAcknowledged(std::chrono::nanoseconds timeout) {
  return measurement_writer_.WaitForAcknowledgments(timeout);
}

int SampleWriters::SettleReaders(std::chrono::nanoseconds quiet, RunTime deadline) const {
  // Polled: a match count offers nothing to block on but the next match, which may never come.
  constexpr auto kPoll = std::chrono::milliseconds(10);
  int readers = measurement_writer_.matched_readers();
  RunTime last_change = std::chrono::steady_clock::now();
  for (RunTime now = last_change; now - last_change < quiet && now < deadline;
       now = std::chrono::steady_clock::now()) {
    std::this_thread::sleep_for(kPoll);
    const int seen = measurement_writer_.matched_readers();
    if (seen != readers) {
      readers = seen;
      last_change = std::chrono::steady_clock::now();
    }
  }
  return readers;
}

bool SampleWriters::Matched(int sample_readers, int setpoint_readers) const {
  return measurement_writer_.matched_readers() >= sample_readers &&
         disturbance_writer_.matched_readers() >= sample_readers &&
         setpoint_writer_.matched_readers() >= setpoint_readers;
}

bool SampleWriters::WaitForReaders(RunTime deadline, int sample_readers,
                                   int setpoint_readers) const {
  return measurement_writer_.WaitForMatch(Left(deadline), sample_readers) &&
         disturbance_writer_.WaitForMatch(Left(deadline), sample_readers) &&
         (setpoint_readers == 0 || setpoint_writer_.WaitForMatch(Left(deadline), setpoint_readers));
}

}  // namespace neurodmc::plant
