#include "tools/replay/recording_source.h"

#include <algorithm>
#include <string>
#include <utility>

namespace neurodmc::replay {

namespace {

Eigen::Map<const Eigen::VectorXd> View(const std::vector<double>& values) {
  return {values.data(), static_cast<Eigen::Index>(values.size())};
}

}  // namespace

RecordingSource::RecordingSource(const Recording& recording, std::vector<double> offsets)
    : recording_(recording), offsets_(std::move(offsets)) {
  if (recording_.samples.empty()) throw RecordingError(recording_.source + ": no sample to replay");
  if (!offsets_.empty() && offsets_.size() != recording_.samples.size()) {
    throw RecordingError("the replay's wall-clock offsets must be one per sample: " +
                         std::to_string(offsets_.size()) + " for " +
                         std::to_string(recording_.samples.size()));
  }
}

plant::SourceShape RecordingSource::shape() const {
  return {static_cast<long>(recording_.samples.size()), 0,
          static_cast<int>(recording_.samples.front().measurement.size()), 0,
          recording_.sample_time};
}

void RecordingSource::Fill(long k, plant::PlantSample* sample) {
  const ReplaySample& recorded = recording_.samples.at(static_cast<std::size_t>(k));
  if (recorded.set_point) setpoint_ = View(*recorded.set_point);
  sample->sequence_number = recorded.sequence_number;
  sample->sample_time = recorded.sample_time;
  sample->measurement = View(recorded.measurement);
  sample->applied_u = View(recorded.applied_u);  // the readback as recorded (or none)
  if (recorded.disturbance) {
    sample->disturbance = View(*recorded.disturbance);
  } else {
    sample->disturbance.resize(0);
  }
  sample->setpoint = setpoint_;
  sample->output_deviation.resize(0);  // no ISE
  sample->setpoint_deviation.resize(0);
  sample->control_due = recorded.recorded_u.has_value();
  // A sample recorded without a control (e.g. rejected) is answered by a status only.
  sample->status_answers = !recorded.recorded_u.has_value();
}

double RecordingSource::TickSeconds(long k) const {
  if (offsets_.empty()) return 0.0;
  const auto next = std::min(static_cast<std::size_t>(k) + 1, offsets_.size() - 1);
  return offsets_[next];
}

}  // namespace neurodmc::replay
