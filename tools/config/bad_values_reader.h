#pragma once

#include "controller/cv_health.h"
#include "tools/config/config_node.h"
#include "tools/config/plant_file.h"

namespace neurodmc::config {

/// A scenario's `bad_values:` section (controller/BAD_VALUES.md):
///   outputs:
///     budget:   [..]   one per CV: bad reads predicted before it is dropped (or sheds the
///                      controller); `none`: a bad reading of it rejects the sample
///     critical: [..]   one per CV, true/false: past its budget it sheds to hold
///     valid:    [..]   one per CV: [min, max] or `none`; the instrument's range, instead of
///                      the plant file's `valid`
///   return_samples: n  the set-point ramp of a CV that comes back
/// Writes the `valid` ranges into @p plant's outputs (so every reader of the ranges sees them).
/// @throws ConfigError for a wrong length, a budget < 0, a critical CV without a budget, a
/// range with min ≥ max, return_samples < 1.
controller::BadValuePolicy ReadBadValues(const ConfigNode& node, PlantFile* plant);

}  // namespace neurodmc::config
