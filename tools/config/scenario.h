#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "controller/cv_health.h"
#include "controller/dmc.h"
#include "controller/neural_dmc.h"
#include "controller/operating_point.h"
#include "controller/step_response_model.h"
#include "learner/disturbance_error_learner.h"
#include "learner/learning_supervisor.h"
#include "tools/config/plant_scenario.h"

namespace neurodmc::config {

/// Where the DMC's step-response model comes from.
struct ModelSpec {
  enum class Source { kTransferFunctions, kStepTest, kCsv };
  Source source = Source::kTransferFunctions;
  std::string file;      ///< the plant file (kTransferFunctions) or the CSV (kCsv)
  int horizon = 0;       ///< coefficients per element (kTransferFunctions, kStepTest)
  Eigen::VectorXd step;  ///< step size per MV and disturbance (kStepTest)
};

/// The `learner:` section as written. An empty scale, delay list or range, or a missing
/// learning rate, means "from the model" (ResolveLearner, learner/LEARNING.md).
struct LearnerConfig {
  std::vector<int> hidden_layers{10};  ///< input = |delays|·nd and output = nu are implied
  bool bias = false;
  double initial_weight_scale = 0.01;
  std::uint64_t seed = 1;
  learner::LearnerUpdate update = learner::LearnerUpdate::kFiltered;
  std::optional<double> learning_rate;  ///< η; none: the update's default
  double regularization = 0.01;         ///< the filtered update's step floor
  double anchor = 0.01;                 ///< the weight of ‖Γ d̂‖² beside the ISE (filtered)
  bool differences = true;              ///< the BPP's inputs after the first are differences
  Eigen::VectorXd output_scale;
  std::vector<int> delays;
  Eigen::VectorXd disturbance_scale;
  /// ± the disturbance range the scales are made for; empty: experiments.training's
  /// disturbance_amplitude.
  Eigen::VectorXd disturbance_range;
  /// `learner.supervisor`; its window defaults to the training cycle's samples when the
  /// scenario has one.
  learner::SupervisorSettings supervisor;
};

/// One YAML scenario: the plant's part (PlantScenario), the controller's model and tuning,
/// the learner, and the in-process experiments' settings. Relative paths are relative to the
/// scenario file. Only what links the controller reads this whole; a plant reads PlantScenario.
struct Scenario : PlantScenario {
  /// What the absolute values on the wire are deviations from (the plant's steady state
  /// unless the scenario's operating_point section says otherwise).
  controller::OperatingPoint operating_point;
  ModelSpec model;
  controller::DmcTuning dmc;
  /// `bad_values`: what a bad CV reading does (empty: it rejects the sample).
  controller::BadValuePolicy bad_values;
  LearnerConfig learner;
  double fault_fraction = 0.5;
  std::vector<std::uint64_t> fault_seeds;
  std::optional<PlantFile> mismatch_plant;  ///< the "real process" of Eq. 15
};

/// @throws ConfigError naming the file, the key and the reason, for every bad value.
Scenario LoadScenario(const std::string& path);

/// The DMC model as the scenario asks: sampled transfer functions, a step test on a
/// fresh simulator of the scenario's plant, or a CSV file.
/// @throws ConfigError when it does not fit the plant (sizes, sample time).
controller::StepResponseModel BuildModel(const Scenario& scenario);

/// The default η of each update (learner/LEARNING.md).
double DefaultLearningRate(learner::LearnerUpdate update);

/// The learner's settings, each as the scenario set it or as made from the model, and where
/// each came from ("scenario" or "model"), for the log, the status and summary.json.
struct ResolvedLearner {
  learner::LearnerUpdate update = learner::LearnerUpdate::kFiltered;
  double learning_rate = 0.0;
  Eigen::VectorXd output_scale, disturbance_scale, disturbance_range;
  std::vector<int> delays;
  int effect_samples = 0;  ///< M, the filtered update's horizon (0 for the paper's)
  std::string output_scale_from, disturbance_scale_from, delays_from, learning_rate_from;
  /// −G(0)⁺ G_d(0) times the range: the steady-state feedforward each MV needs at most
  Eigen::VectorXd largest_feedforward;
};

/// @throws ConfigError when a scale must come from the model but cannot (no disturbance
/// range declared, no disturbance effect in the model).
ResolvedLearner ResolveLearner(const Scenario& scenario,
                               const controller::StepResponseModel& model);

/// One line per setting, e.g. "output_scale 0.153 0.305 (model: 2 × the steady-state
/// feedforward over the range ± 0.5)".
std::string DescribeLearner(const ResolvedLearner& learner);

/// The learner, with weights initialised from the scenario's seed.
learner::DisturbanceErrorLearner BuildLearner(const Scenario& scenario,
                                              const controller::StepResponseModel& model);

enum class ControllerKind { kDmc, kFeedforwardDmc, kNeuralDmc };
controller::NeuralDmc BuildController(const Scenario& scenario,
                                      const controller::StepResponseModel& model,
                                      ControllerKind kind);

}  // namespace neurodmc::config
