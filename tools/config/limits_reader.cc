#include "tools/config/limits_reader.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace neurodmc::config {
namespace {

// A list of numbers or `none` (infinite: @p absent), one per entry; empty when not given.
Eigen::VectorXd ReadEntries(const ConfigNode& parent, const std::string& key, int size,
                            double absent) {
  if (!parent.Has(key)) return {};
  const ConfigNode node = parent[key];
  if (!node.IsSequence() || static_cast<int>(node.size()) != size) {
    node.Fail("expected a list of " + std::to_string(size) + " numbers (or `none`)");
  }
  Eigen::VectorXd values(size);
  for (int i = 0; i < size; ++i) {
    const ConfigNode entry = node.At(static_cast<std::size_t>(i));
    values[i] = !entry.IsSequence() && entry.AsString() == "none" ? absent : entry.AsDouble();
  }
  return values;
}

}  // namespace

controller::MoveLimits ReadLimits(const ConfigNode& node, const PlantFile& plant) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  if (!node.IsMap()) node.Fail("expected a map with inputs and/or outputs");
  controller::MoveLimits limits;
  if (node.Has("inputs")) {
    const ConfigNode inputs = node["inputs"];
    if (!inputs.IsMap()) inputs.Fail("expected a map with min, max and/or rate");
    limits.u_min = ReadEntries(inputs, "min", plant.num_inputs(), -kInfinity);
    limits.u_max = ReadEntries(inputs, "max", plant.num_inputs(), kInfinity);
    limits.rate = ReadEntries(inputs, "rate", plant.num_inputs(), kInfinity);
  }
  if (node.Has("outputs")) {
    const ConfigNode outputs = node["outputs"];
    if (!outputs.IsMap()) outputs.Fail("expected a map with min, max and/or weight");
    limits.y_min = ReadEntries(outputs, "min", plant.num_outputs(), -kInfinity);
    limits.y_max = ReadEntries(outputs, "max", plant.num_outputs(), kInfinity);
    limits.y_weight = ReadEntries(outputs, "weight", plant.num_outputs(),
                                  controller::MoveLimits::kDefaultCvWeight);
  }
  try {
    (void)limits.Completed(plant.num_inputs(), plant.num_outputs());
  } catch (const std::invalid_argument& e) {
    node.Fail(e.what());
  }
  return limits;
}

}  // namespace neurodmc::config
