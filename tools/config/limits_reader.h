#pragma once

#include "controller/move_limits.h"
#include "tools/config/config_node.h"
#include "tools/config/plant_file.h"

namespace neurodmc::config {

/// A scenario's `limits:` section (absolute engineering units, as on the wire):
///   inputs:  {min: [..], max: [..], rate: [..]}     one per MV; hard (on U = U_c + U_n)
///   outputs: {min: [..], max: [..], weight: [..]}   one per CV; soft (slack, weighted)
/// Every key is optional; an entry `none` means no limit there.
/// @throws ConfigError for a wrong length, a non-number, min > max, a rate or weight ≤ 0.
controller::MoveLimits ReadLimits(const ConfigNode& node, const PlantFile& plant);

}  // namespace neurodmc::config
