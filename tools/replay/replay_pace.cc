#include "tools/replay/replay_pace.h"

#include <cmath>

namespace neurodmc::replay {

std::vector<double> WallClockOffsets(const Recording& recording, double seconds_per_time_unit,
                                     double speed) {
  if (!(speed > 0.0) || !(seconds_per_time_unit > 0.0)) {
    throw RecordingError("the replay speed and the time unit must be positive");
  }
  const double scale = seconds_per_time_unit / speed;
  std::vector<double> offsets;
  offsets.reserve(recording.samples.size());
  double previous_time = 0.0;
  for (const ReplaySample& sample : recording.samples) {
    if (offsets.empty()) {
      offsets.push_back(0.0);
      previous_time = std::isfinite(sample.sample_time) ? sample.sample_time : 0.0;
      continue;
    }
    double time = sample.sample_time;
    if (!std::isfinite(time) || time < previous_time) time = previous_time + recording.sample_time;
    offsets.push_back(offsets.back() + (time - previous_time) * scale);
    previous_time = time;
  }
  return offsets;
}

}  // namespace neurodmc::replay
