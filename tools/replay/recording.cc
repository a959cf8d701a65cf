#include "tools/replay/recording.h"

namespace neurodmc::replay {

Recording SelectRange(const Recording& recording, std::uint64_t from, std::uint64_t to) {
  Recording selected = recording;
  selected.samples.clear();
  std::optional<std::vector<double>> in_force;
  for (const ReplaySample& sample : recording.samples) {
    if (sample.set_point) in_force = sample.set_point;
    if (sample.sequence_number < from || sample.sequence_number > to) continue;
    selected.samples.push_back(sample);
    if (selected.samples.size() == 1) selected.samples.front().set_point = in_force;
  }
  if (selected.samples.empty()) {
    throw RecordingError(recording.source + ": no sample with a sequence number from " +
                         std::to_string(from) + " to " + std::to_string(to) + " (it holds " +
                         (recording.samples.empty()
                              ? std::string("none")
                              : std::to_string(recording.samples.front().sequence_number) + " to " +
                                    std::to_string(recording.samples.back().sequence_number)) +
                         ")");
  }
  return selected;
}

}  // namespace neurodmc::replay
