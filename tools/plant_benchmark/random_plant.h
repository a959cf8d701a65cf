#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "plant/transfer_function_matrix.h"

namespace neurodmc::plant_benchmark {

/// What a random plant is drawn from (issue 11). Times are in samples (the plants sample
/// every 1 min).
struct RandomPlantRanges {
  int min_size = 2;  ///< ny = nu, drawn uniformly from [min_size, max_size]
  int max_size = 4;
  int min_disturbances = 1;  ///< nd, drawn uniformly from [min, max]
  int max_disturbances = 3;
  double max_condition = 100.0;   ///< cond(G(0)) is log-uniform in [1, max_condition]
  double min_largest_gain = 1.0;  ///< the largest |G(0)_ij| is log-uniform in [min, max]
  double max_largest_gain = 10.0;
  double min_time_constant = 2.0;  ///< every τ is uniform in [min, max]
  double max_time_constant = 10.0;
  double max_input_dead_time = 3.0;  ///< MV dead times are uniform in [0, max]
  /// A disturbance's dead time to CV i is uniform in [0, θ_i + this], θ_i the smallest MV
  /// dead time to CV i: up to this many samples later than the fastest MV can answer, or
  /// earlier (a disturbance no feedforward can cancel wholly).
  double max_extra_disturbance_dead_time = 3.0;
  /// |G_d(0)_ik| is uniform in [this, 1] × the largest |G(0)_ij|, with a random sign.
  double min_disturbance_gain_fraction = 0.2;
};

/// A stable FOPDT plant: ny = nu outputs and inputs, nd measured disturbances, with
/// G(0) = U · diag(σ) · Vᵀ for random orthogonal U, V and log-spaced σ.
struct RandomPlant {
  std::uint64_t seed = 0;
  std::string name;
  int size = 0;  ///< ny = nu
  int num_disturbances = 0;
  double condition = 1.0;  ///< the drawn cond(G(0)) = σ_max / σ_min
  double sample_time = 1.0;
  Eigen::MatrixXd steady_gain;              ///< G(0), ny × nu
  Eigen::MatrixXd disturbance_steady_gain;  ///< G_d(0), ny × nd
  plant::TransferFunctionMatrix transfer_functions{1, 1, 0, {{}}};
  Eigen::VectorXd output_steady_state, input_steady_state, disturbance_steady_state;
};

/// The seed of plant @p index of a benchmark seeded with @p base_seed (SplitMix64 of both,
/// so that neighbouring bases give unrelated benchmarks).
std::uint64_t PlantSeed(std::uint64_t base_seed, int index);

/// Draws a plant from @p seed (common/random.h's generator: the same seed gives the same
/// plant, bit for bit).
/// @throws std::invalid_argument when the ranges are empty or out of order.
RandomPlant MakeRandomPlant(std::uint64_t seed, const RandomPlantRanges& ranges = {});

/// The plant file (plant/models/*.yaml, type transfer_function_matrix). Every number is
/// written with 17 significant digits, so LoadPlantFile reads back the same doubles.
std::string PlantFileYaml(const RandomPlant& plant);

/// The largest θ + factor · τ over the plant's elements (MVs and disturbances), in
/// samples: the time by which every step response is within e^{-factor} of its gain.
double SlowestSettling(const RandomPlant& plant, double factor);

}  // namespace neurodmc::plant_benchmark
