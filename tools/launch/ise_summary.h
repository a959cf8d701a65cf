#pragma once

#include <string>

namespace neurodmc::launch {

/// The ISE per cycle of a monitor's summary.json, one line per cycle with its total, for the
/// end of a launch; "no summary at …" when the file is missing, nothing when it holds no
/// ISE (a run that ended early).
std::string IseSummary(const std::string& summary_json, const std::string& loop_id);

}  // namespace neurodmc::launch
