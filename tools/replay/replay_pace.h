#pragma once

#include <vector>

#include "tools/replay/recording.h"

namespace neurodmc::replay {

/// When each sample is due, in wall-clock seconds after the first one: its recorded plant
/// time since the first sample, in seconds (× @p seconds_per_time_unit), divided by
/// @p speed (1: the original pace; 10: ten times faster). A sample without a usable time
/// (NaN, or earlier than the one before) is due one nominal sample time after the one
/// before, so the offsets never decrease.
/// @throws RecordingError when speed or seconds_per_time_unit is not positive.
std::vector<double> WallClockOffsets(const Recording& recording, double seconds_per_time_unit,
                                     double speed);

}  // namespace neurodmc::replay
