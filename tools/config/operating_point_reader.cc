#include "tools/config/operating_point_reader.h"

namespace neurodmc::config {
namespace {

// A list of values, or the word `capture`. Returns whether it was `capture`.
bool ReadValuesOrCapture(const ConfigNode& node, int size, Eigen::VectorXd* values) {
  if (!node.IsSequence()) {
    if (node.AsString() == "capture") return true;
    node.Fail("expected a list of " + std::to_string(size) + " numbers or 'capture'");
  }
  *values = node.AsVector(size);
  return false;
}

}  // namespace

controller::ValidRanges ValidRangesOf(const PlantFile& plant) {
  auto fill = [](const std::vector<SignalInfo>& signals, Eigen::VectorXd* min,
                 Eigen::VectorXd* max) {
    min->resize(static_cast<Eigen::Index>(signals.size()));
    max->resize(static_cast<Eigen::Index>(signals.size()));
    for (std::size_t i = 0; i < signals.size(); ++i) {
      const auto [low, high] = ValidRangeOf(signals[i]);
      (*min)[static_cast<Eigen::Index>(i)] = low;
      (*max)[static_cast<Eigen::Index>(i)] = high;
    }
  };
  controller::ValidRanges ranges;
  fill(plant.outputs, &ranges.output_min, &ranges.output_max);
  fill(plant.disturbances, &ranges.disturbance_min, &ranges.disturbance_max);
  return ranges;
}

controller::OperatingPoint SteadyStateOperatingPoint(const PlantFile& plant) {
  const SteadyState steady = SteadyStateOf(plant);
  return {steady.outputs, steady.inputs, steady.disturbances, false, false};
}

controller::OperatingPoint ReadOperatingPoint(const ConfigNode& node, const PlantFile& plant) {
  controller::OperatingPoint point = SteadyStateOperatingPoint(plant);
  if (!node.IsMap()) node.Fail("expected a map with outputs, inputs and/or disturbances");
  if (node.Has("outputs")) {
    point.capture_outputs =
        ReadValuesOrCapture(node["outputs"], plant.num_outputs(), &point.outputs);
  }
  if (node.Has("inputs")) {
    point.capture_inputs = ReadValuesOrCapture(node["inputs"], plant.num_inputs(), &point.inputs);
  }
  if (node.Has("disturbances")) {
    point.capture_disturbances =
        ReadValuesOrCapture(node["disturbances"], plant.num_disturbances(), &point.disturbances);
  }
  return point;
}

}  // namespace neurodmc::config
