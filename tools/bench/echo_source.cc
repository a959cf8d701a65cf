#include "tools/bench/echo_source.h"

#include <utility>

namespace neurodmc::bench {

EchoSource::EchoSource(const plant::PlantSample& latest, plant::PlantSample initial, long samples,
                       double sample_time)
    : latest_(latest), initial_(std::move(initial)), samples_(samples), sample_time_(sample_time) {}

plant::SourceShape EchoSource::shape() const {
  return {samples_, 0, static_cast<int>(initial_.measurement.size()), 0, sample_time_};
}

void EchoSource::Fill(long k, plant::PlantSample* sample) {
  const plant::PlantSample& from = latest_.measurement.size() > 0 ? latest_ : initial_;
  sample->sequence_number = static_cast<std::uint64_t>(k);
  sample->sample_time = static_cast<double>(k) * sample_time_;
  sample->measurement = from.measurement;
  sample->disturbance = from.disturbance;
  sample->setpoint.resize(0);
  sample->output_deviation.resize(0);
  sample->setpoint_deviation.resize(0);
  sample->control_due = true;
  sample->status_answers = false;
}

}  // namespace neurodmc::bench
