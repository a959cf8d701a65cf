#pragma once

#include <string>

#include "tools/replay/recording.h"

namespace neurodmc::replay {

/// Reads one loop of a neurodmc-monitor sample log (tools/monitor/log_reader.h) into the
/// samples to replay:
///   - per sequence number the first Measurement, the first Disturbance and the first
///     ControlAction's u (repeats and a restarted controller's second answers are dropped);
///   - a SetPoint goes before the first measurement whose sample_time is at or after its
///     own (the plant stamps a set point with the sample it starts at), or, without a
///     sample time, before the first measurement that arrived after it; of several that
///     land on one sample the last one counts; one after the last measurement is dropped.
/// @param loop_id the recorded loop to read; "" means the log's own loop (the only one
///        recorded in an --all-loops log).
/// @throws RecordingError when the file is missing or is not a sample log, when the loop is
///         not in it (the message lists the loops it holds), or when it has no measurement.
Recording ReadLogRecording(const std::string& path, const std::string& loop_id = {});

}  // namespace neurodmc::replay
