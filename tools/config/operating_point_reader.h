#pragma once

#include "controller/operating_point.h"
#include "controller/valid_ranges.h"
#include "tools/config/config_node.h"
#include "tools/config/plant_file.h"

namespace neurodmc::config {

/// The plant file's steady state (outputs, inputs, disturbances) as an operating point.
controller::OperatingPoint SteadyStateOperatingPoint(const PlantFile& plant);

/// The readings the controller accepts: each output's and disturbance's `valid` range, or
/// the default around its steady state (ValidRangeOf).
controller::ValidRanges ValidRangesOf(const PlantFile& plant);

/// A scenario's `operating_point:` section, over the plant file's steady state:
///   outputs: [96.25, 0.5] | capture      (capture: the first measurement, bumpless)
///   inputs: [1.95, 1.71] | capture       (capture: the first applied-MV readback)
///   disturbances: [2.45] | capture
/// Each key is optional. @throws ConfigError for a wrong length or a non-number.
controller::OperatingPoint ReadOperatingPoint(const ConfigNode& node, const PlantFile& plant);

}  // namespace neurodmc::config
