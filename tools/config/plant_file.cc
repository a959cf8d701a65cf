#include "tools/config/plant_file.h"

#include <algorithm>
#include <cmath>

#include "plant/transfer_function_plant.h"
#include "tools/config/config_node.h"
#include "tools/config/file_schemas.h"

namespace neurodmc::config {

std::pair<double, double> ValidRangeOf(const SignalInfo& signal) {
  if (signal.valid) return *signal.valid;
  const double span = 1000.0 * std::max(1.0, std::abs(signal.steady_state));
  return {signal.steady_state - span, signal.steady_state + span};
}

namespace {

std::vector<SignalInfo> ReadSignals(const ConfigNode& list, bool need_steady_state) {
  std::vector<SignalInfo> signals;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode entry = list.At(i);
    SignalInfo info;
    info.name = entry["name"].AsString();
    info.unit = entry.Has("unit") ? entry["unit"].AsString() : "";
    if (need_steady_state || entry.Has("steady_state")) {
      info.steady_state = entry["steady_state"].AsDouble();
    }
    if (entry.Has("valid")) {
      const Eigen::VectorXd range = entry["valid"].AsVector(2);
      if (!(range[0] < range[1]) || !range.allFinite()) {
        entry["valid"].Fail("expected [min, max] with min < max, both finite");
      }
      info.valid = std::make_pair(range[0], range[1]);
    }
    signals.push_back(info);
  }
  if (signals.empty()) list.Fail("needs at least one entry");
  return signals;
}

plant::TransferFunctionMatrix ReadTransferFunctions(const ConfigNode& rows, const PlantFile& file) {
  if (static_cast<int>(rows.size()) != file.num_outputs()) {
    rows.Fail("needs one row per output (" + std::to_string(file.num_outputs()) + "), got " +
              std::to_string(rows.size()));
  }
  const int columns = file.num_inputs() + file.num_disturbances();
  std::vector<plant::FirstOrderDeadTime> elements;
  for (int row = 0; row < file.num_outputs(); ++row) {
    const ConfigNode line = rows.At(static_cast<std::size_t>(row));
    if (static_cast<int>(line.size()) != columns) {
      line.Fail("needs one [gain, time_constant, dead_time] per input and disturbance (" +
                std::to_string(columns) + "), got " + std::to_string(line.size()));
    }
    for (int column = 0; column < columns; ++column) {
      const ConfigNode element = line.At(static_cast<std::size_t>(column));
      const Eigen::VectorXd v = element.AsVector(3);
      if (v(1) <= 0.0) element.Fail("time constant must be > 0, got " + std::to_string(v(1)));
      if (v(2) < 0.0) element.Fail("dead time must be ≥ 0, got " + std::to_string(v(2)));
      elements.push_back({v(0), v(1), v(2)});
    }
  }
  return plant::TransferFunctionMatrix(file.num_outputs(), file.num_inputs(),
                                       file.num_disturbances(), std::move(elements));
}

}  // namespace

Eigen::VectorXd SteadyStateOf(const std::vector<SignalInfo>& signals) {
  Eigen::VectorXd values(static_cast<Eigen::Index>(signals.size()));
  for (std::size_t i = 0; i < signals.size(); ++i) {
    values[static_cast<Eigen::Index>(i)] = signals[i].steady_state;
  }
  return values;
}

SteadyState SteadyStateOf(const PlantFile& file) {
  return {SteadyStateOf(file.outputs), SteadyStateOf(file.inputs),
          SteadyStateOf(file.disturbances)};
}

PlantFile LoadPlantFile(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  CheckKnownKeys(root.yaml(), PlantFileSchema(), path);
  PlantFile file;
  file.path = path;
  file.name = root["name"].AsString();
  file.type = root["type"].AsString();
  file.time_unit = root.Has("time_unit") ? root["time_unit"].AsString() : "";
  file.sample_time = root["sample_time"].AsPositiveDouble();
  const bool williams_otto = file.type == "williams_otto";
  if (!williams_otto && file.type != "transfer_function_matrix") {
    root["type"].Fail("unknown plant type '" + file.type +
                      "' (expected transfer_function_matrix or williams_otto)");
  }
  file.outputs = ReadSignals(root["outputs"], false);
  file.inputs = ReadSignals(root["inputs"], williams_otto);
  file.disturbances = root.Has("disturbances") ? ReadSignals(root["disturbances"], williams_otto)
                                               : std::vector<SignalInfo>{};
  if (williams_otto) {
    if (file.num_outputs() != 2 || file.num_inputs() != 2 || file.num_disturbances() != 1) {
      root.Fail(
          "a williams_otto plant has 2 outputs (x_c, x_g), 2 inputs (F_a, T_r) and 1 "
          "disturbance (F_b)");
    }
    if (root.Has("parameters")) {
      const ConfigNode p = root["parameters"];
      if (p.Has("density")) file.williams_otto.density = p["density"].AsPositiveDouble();
      if (p.Has("volume")) file.williams_otto.volume = p["volume"].AsPositiveDouble();
    }
    if (root.Has("solver")) {
      const ConfigNode s = root["solver"];
      if (s.Has("relative_tolerance"))
        file.tolerances.relative = s["relative_tolerance"].AsPositiveDouble();
      if (s.Has("absolute_tolerance"))
        file.tolerances.absolute = s["absolute_tolerance"].AsPositiveDouble();
    }
    // The CVs' operating values are what the reactor settles at with these inputs.
    try {
      const plant::WilliamsOttoState steady = plant::SolveWilliamsOttoSteadyState(
          file.williams_otto, file.inputs[0].steady_state, file.disturbances[0].steady_state,
          file.inputs[1].steady_state);
      file.outputs[0].steady_state = steady[plant::kXc];
      file.outputs[1].steady_state = steady[plant::kXg];
    } catch (const std::exception& e) {
      root["inputs"].Fail(std::string("no steady state at these operating inputs: ") + e.what());
    }
  } else {
    try {
      file.transfer_functions = ReadTransferFunctions(root["transfer_functions"], file);
    } catch (const std::invalid_argument& e) {
      root["transfer_functions"].Fail(e.what());
    }
  }
  return file;
}

std::unique_ptr<plant::Plant> MakePlant(const PlantFile& file) {
  if (file.transfer_functions) {
    return std::make_unique<plant::TransferFunctionPlant>(*file.transfer_functions,
                                                          file.sample_time);
  }
  const plant::WilliamsOttoOperatingPoint point{
      file.inputs[0].steady_state, file.inputs[1].steady_state, file.disturbances[0].steady_state};
  return std::make_unique<plant::WilliamsOttoPlant>(file.williams_otto, point, file.sample_time,
                                                    file.tolerances);
}

}  // namespace neurodmc::config
