#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plant/plant.h"
#include "plant/transfer_function_matrix.h"
#include "plant/williams_otto_plant.h"

namespace neurodmc::config {

/// A named signal of the plant, with the steady state its deviations are taken from.
struct SignalInfo {
  std::string name;
  std::string unit;
  double steady_state = 0.0;
  /// The range a reading can have (the plant file's `valid`); none: the default around the
  /// steady state (ValidRangeOf).
  std::optional<std::pair<double, double>> valid{};
};

/// The readings of @p signal the controller accepts: its `valid` range, or the steady state
/// ± 1000 · max(1, |steady state|) (a sensor reading a thousand spans away is no reading).
std::pair<double, double> ValidRangeOf(const SignalInfo& signal);

/// A plant file (plant/models/*.yaml): what the plant is and how to build it.
struct PlantFile {
  std::string path;
  std::string name;
  std::string type;  ///< "transfer_function_matrix" or "williams_otto"
  std::string time_unit;
  double sample_time = 0.0;
  std::vector<SignalInfo> outputs, inputs, disturbances;
  std::optional<plant::TransferFunctionMatrix> transfer_functions;  ///< first type only
  plant::WilliamsOttoParameters williams_otto;                      ///< second type only
  plant::IntegratorTolerances tolerances;

  int num_outputs() const { return static_cast<int>(outputs.size()); }
  int num_inputs() const { return static_cast<int>(inputs.size()); }
  int num_disturbances() const { return static_cast<int>(disturbances.size()); }
};

/// The steady state of a list of signals, in their order.
Eigen::VectorXd SteadyStateOf(const std::vector<SignalInfo>& signals);

/// The plant file's steady state: the absolute values its deviation variables are taken
/// from (a simulated plant publishes steady state + deviation).
struct SteadyState {
  Eigen::VectorXd outputs, inputs, disturbances;
};
SteadyState SteadyStateOf(const PlantFile& file);

/// @throws ConfigError naming the file, the key and the reason.
PlantFile LoadPlantFile(const std::string& path);

/// A fresh simulator of the plant file, at its steady state.
std::unique_ptr<plant::Plant> MakePlant(const PlantFile& file);

}  // namespace neurodmc::config
