#include "tools/config/bad_values_reader.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace neurodmc::config {
namespace {

bool IsNone(const ConfigNode& entry) { return !entry.IsSequence() && entry.AsString() == "none"; }

// A list of one entry per CV.
ConfigNode PerCv(const ConfigNode& parent, const std::string& key, int size,
                 const std::string& what) {
  const ConfigNode node = parent[key];
  if (!node.IsSequence() || static_cast<int>(node.size()) != size) {
    node.Fail("expected a list of " + std::to_string(size) + " entries, one per CV: " + what);
  }
  return node;
}

}  // namespace

controller::BadValuePolicy ReadBadValues(const ConfigNode& node, PlantFile* plant) {
  if (!node.IsMap()) node.Fail("expected a map with outputs (and return_samples)");
  const int ny = plant->num_outputs();
  controller::BadValuePolicy policy;
  policy.budget = Eigen::VectorXi::Constant(ny, -1);
  policy.critical.assign(static_cast<std::size_t>(ny), false);
  const ConfigNode outputs = node["outputs"];
  if (!outputs.IsMap()) outputs.Fail("expected a map with budget, critical and/or valid");
  if (outputs.Has("budget")) {
    const ConfigNode budget = PerCv(outputs, "budget", ny, "an integer ≥ 0 or `none`");
    for (int i = 0; i < ny; ++i) {
      const ConfigNode entry = budget.At(static_cast<std::size_t>(i));
      if (IsNone(entry)) continue;
      policy.budget[i] = entry.AsInt();
      if (policy.budget[i] < 0) entry.Fail("a budget is ≥ 0 (0: dropped at the first bad read)");
    }
  }
  if (outputs.Has("critical")) {
    const ConfigNode critical = PerCv(outputs, "critical", ny, "true or false");
    for (int i = 0; i < ny; ++i) {
      const ConfigNode entry = critical.At(static_cast<std::size_t>(i));
      policy.critical[static_cast<std::size_t>(i)] = entry.AsBool();
      if (policy.critical[static_cast<std::size_t>(i)] && policy.budget[i] < 0) {
        entry.Fail("a critical CV needs a budget (0: it sheds at the first bad read)");
      }
    }
  }
  if (outputs.Has("valid")) {
    const ConfigNode valid = PerCv(outputs, "valid", ny, "[min, max] or `none`");
    for (int i = 0; i < ny; ++i) {
      const ConfigNode entry = valid.At(static_cast<std::size_t>(i));
      if (IsNone(entry)) continue;
      const Eigen::VectorXd range = entry.AsVector(2);
      if (!std::isfinite(range[0]) || !std::isfinite(range[1]) || range[0] >= range[1]) {
        entry.Fail("expected [min, max] with min < max, both finite");
      }
      plant->outputs[static_cast<std::size_t>(i)].valid = std::make_pair(range[0], range[1]);
    }
  }
  if (node.Has("return_samples")) policy.return_samples = node["return_samples"].AsPositiveInt();
  try {
    policy.Validate(ny);
  } catch (const std::invalid_argument& e) {
    node.Fail(e.what());
  }
  return policy;
}

}  // namespace neurodmc::config
