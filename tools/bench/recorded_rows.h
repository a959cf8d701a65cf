#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace neurodmc::bench {

/// The distinct samples (loop id, sequence number) of each per-sample table of a monitor's
/// sample log (tools/monitor/sample_log.h): measurement, disturbance, control_action and
/// controller_status. A repeat of a sample counts once, so a log without loss holds
/// loops × samples in each.
/// @throws std::runtime_error when the file is not a readable sample log.
std::map<std::string, std::uint64_t> DistinctSamplesPerTable(const std::string& db_path);

}  // namespace neurodmc::bench
