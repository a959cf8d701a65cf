#pragma once

#include <string>
#include <vector>

#include "tools/monitor/log_export.h"
#include "tools/monitor/monitor.h"

namespace neurodmc::monitor {

/// What an export wrote, for stdout: per loop its files, its counts and the ISE of its last
/// ten complete cycles; the overall summary when there is not exactly one loop.
std::string ExportReport(const ExportResult& result, const std::string& db);

/// Whether two lists of cycles have the same numbers and the same ISE, bit for bit.
bool SameCycles(const std::vector<CycleResult>& a, const std::vector<CycleResult>& b);

/// The loops of @p result whose ISE per cycle, replayed from the log, differs from what
/// @p live computed as the samples came; each is warned about. Empty when they agree.
std::vector<std::string> CheckReplayAgainstLive(const ExportResult& result, const Monitor& live);

}  // namespace neurodmc::monitor
