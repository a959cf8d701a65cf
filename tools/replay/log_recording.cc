#include "tools/replay/log_recording.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <variant>

#include "tools/monitor/log_reader.h"

namespace neurodmc::replay {

namespace {

std::string Joined(const std::vector<std::string>& ids) {
  std::string text;
  for (const std::string& id : ids) text += (text.empty() ? "'" : ", '") + id + "'";
  return text.empty() ? "none" : text;
}

// The loop to read: the one asked for, else the log's own.
std::string ChooseLoop(const std::string& path, const monitor::SampleLogContents& log,
                       const std::string& asked) {
  const std::vector<std::string> ids = log.LoopIds();
  if (!asked.empty()) {
    if (std::find(ids.begin(), ids.end(), asked) == ids.end()) {
      throw RecordingError(path + ": loop '" + asked + "' is not in the log (it holds " +
                           Joined(ids) + ")");
    }
    return asked;
  }
  if (!log.meta.all_loops) return log.meta.loop_id;
  if (ids.size() == 1) return ids.front();
  throw RecordingError(path + ": the log holds loops " + Joined(ids) +
                       ": choose one with --source-loop");
}

struct PendingSetPoint {
  std::uint64_t rx;
  double sample_time;
  std::vector<double> values;
};

}  // namespace

Recording ReadLogRecording(const std::string& path, const std::string& loop_id) {
  monitor::SampleLogContents log;
  try {
    log = monitor::ReadSampleLog(path);
  } catch (const std::exception& e) {
    throw RecordingError(e.what());
  }
  const std::string loop = ChooseLoop(path, log, loop_id);

  Recording recording;
  recording.source = path;
  recording.loop_id = loop;
  recording.time_unit = log.meta.time_unit;
  recording.sample_time = log.meta.shape.sample_time;
  recording.input_names = log.meta.names.inputs;

  std::map<std::uint64_t, ReplaySample> by_sequence;
  std::map<std::uint64_t, std::uint64_t> measurement_rx;  // sequence → arrival
  std::map<std::uint64_t, std::vector<double>> disturbances, controls;
  std::vector<PendingSetPoint> set_points;
  for (const monitor::LogRecord& record : log.records) {
    if (const auto* m = std::get_if<neurodmc::Measurement>(&record.item)) {
      if (m->loop_id() != loop || by_sequence.count(m->sequence_number())) continue;
      ReplaySample& sample = by_sequence[m->sequence_number()];
      sample.sequence_number = m->sequence_number();
      sample.sample_time = m->sample_time();
      sample.measurement = m->values();
      sample.applied_u = m->applied_u();
      measurement_rx[m->sequence_number()] = record.rx;
    } else if (const auto* d = std::get_if<neurodmc::Disturbance>(&record.item)) {
      if (d->loop_id() == loop) disturbances.emplace(d->sequence_number(), d->values());
    } else if (const auto* c = std::get_if<neurodmc::ControlAction>(&record.item)) {
      if (c->loop_id() == loop) controls.emplace(c->sequence_number(), c->u());
    } else if (const auto* p = std::get_if<neurodmc::SetPoint>(&record.item)) {
      if (p->loop_id() == loop) set_points.push_back({record.rx, p->sample_time(), p->values()});
    }
  }
  if (by_sequence.empty()) {
    throw RecordingError(path + ": no measurement of loop '" + loop + "' in the log");
  }
  for (auto& [sequence, sample] : by_sequence) {
    if (auto d = disturbances.find(sequence); d != disturbances.end())
      sample.disturbance = d->second;
    if (auto c = controls.find(sequence); c != controls.end()) sample.recorded_u = c->second;
    recording.samples.push_back(std::move(sample));
  }
  // Set points in arrival order, so that the last of several for one sample wins.
  for (const PendingSetPoint& p : set_points) {
    auto target = recording.samples.end();
    if (std::isfinite(p.sample_time)) {
      target = std::find_if(recording.samples.begin(), recording.samples.end(),
                            [&](const ReplaySample& s) { return s.sample_time >= p.sample_time; });
    } else {
      target = std::find_if(
          recording.samples.begin(), recording.samples.end(),
          [&](const ReplaySample& s) { return measurement_rx[s.sequence_number] > p.rx; });
    }
    if (target != recording.samples.end()) target->set_point = p.values;
  }
  return recording;
}

}  // namespace neurodmc::replay
