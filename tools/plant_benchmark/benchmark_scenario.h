#pragma once

#include <cstdint>
#include <string>

#include "tools/plant_benchmark/random_plant.h"

namespace neurodmc::plant_benchmark {

/// A random plant's scenario: the DMC model and tuning, and the two patterns, by a fixed
/// rule (ChooseSettings).
struct BenchmarkSettings {
  int model_horizon = 0;               ///< samples: every step response within 1e-6 of its gain
  int prediction_horizon = 0;          ///< P: the slowest element's 95 % settling, within [10, 40]
  int control_horizon = 10;            ///< N
  double move_suppression = 0.0;       ///< Λ, the same for every MV: 0.01 σ_min(G(0))
  int step_samples = 0;                ///< samples each training step holds
  int steps = 10;                      ///< random steps per training cycle
  double disturbance_amplitude = 1.0;  ///< every disturbance's levels are in ±this
  std::uint64_t training_seed = 0;
  std::uint64_t generalization_seed = 0;  ///< the unseen pattern
  int cycles = 40;                        ///< training cycles
};

/// The rule, from the plant alone (see tools/plant_benchmark/README.md for why):
/// - model horizon: the slowest θ + 14 τ (e^{-14} ≈ 1e-6 left of any step response);
/// - P: the slowest θ + 3 τ (95 %), at least 10 and at most 40; Γ = 1;
/// - N = 10: with 5 moves the DMC of an ill-conditioned plant cannot shape what its weak
///   direction needs and leaves a slow tail (DMC alone's ISE about halves from 5 to 10);
///   more than 10 changes little;
/// - Λ = 0.01 · σ_min(G(0)) for every MV: small against the gain of every input direction,
///   so that the DMC answers in the weak directions too (DMC alone's ISE within about 6 % of
///   its Λ → 0 limit), while [ΓA; Λ] stays well conditioned;
/// - a training step holds the slowest θ + 5 τ, plus the slowest MV dead time (the DMC's
///   answer comes after it), so that each settles before the next.
BenchmarkSettings ChooseSettings(const RandomPlant& plant, int cycles);

/// How the scenario's `learner:` section is written.
struct LearnerSection {
  /// A whole section with scales computed from the plant (HandLearnerYaml), for a tree
  /// whose learner keys are still required.
  bool hand_scales = false;
  /// Keys merged over the section (a YAML map, e.g. "{learning_rate: 0.02}"); a key here
  /// replaces the same key of the hand scales.
  std::string extra_yaml;
};

/// Hand scales: the 10-neuron network of Fig. 3 on D(k − n), n = 0..3, at η = 0.01 (the
/// Wood-Berry scenario's); disturbance_scale = the amplitude; output_scale_j = 2 ×
/// Σ_k |(G(0)⁻¹ G_d(0))_jk| · amplitude, the largest steady feedforward move of MV j.
std::string HandLearnerYaml(const RandomPlant& plant, const BenchmarkSettings& settings);

/// The learner section's map as one YAML flow map: "{}" by default (every key defaulted).
/// @throws std::invalid_argument when extra_yaml is not a YAML map.
std::string LearnerYaml(const RandomPlant& plant, const BenchmarkSettings& settings,
                        const LearnerSection& section);

/// The scenario file (tools/scenarios/*.yaml), its plant and model both @p plant_file
/// (relative to the scenario).
std::string ScenarioYaml(const RandomPlant& plant, const BenchmarkSettings& settings,
                         const std::string& learner_yaml, const std::string& plant_file);

}  // namespace neurodmc::plant_benchmark
