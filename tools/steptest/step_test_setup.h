#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "controller/step_response_identification.h"
#include "controller/step_test_plan.h"
#include "tools/config/scenario.h"

namespace neurodmc::steptest {

/// What neurodmc-steptest is asked for on its command line; an empty or non-positive value
/// takes the default named.
struct StepTestRequest {
  std::vector<double> step;  ///< per MV, in its units; empty: the scenario's step_test steps
  std::vector<double> base;  ///< per MV; empty: the plant file's steady states
  int horizon = 0;           ///< coefficients to identify; 0: the scenario's model horizon
  int hold = 0;              ///< samples per level; 0: the horizon
  int repeats = 1;
  int settle = -1;  ///< samples at the base first; < 0: the horizon
  bool both_directions = false;
  bool identify_disturbance = false;
  std::string smoothing = "none";  ///< none, auto, or a weight ≥ 0
};

/// The plan and the fit that a request makes on a scenario's plant.
struct StepTestSetup {
  controller::StepTestSettings plan;
  controller::IdentificationSettings identification;
};

/// Everything that can be wrong with the settings fails here, before any DDS entity: sizes,
/// the plan, and whether the plan's MV moves can determine every coefficient at all (the
/// rank of the fit depends on the regressors only, so a fit of a silent record tells).
/// @throws config::ConfigError naming the option ("command line", "--step", the reason).
StepTestSetup MakeStepTestSetup(const StepTestRequest& request, const config::Scenario& scenario);

/// The names of @p signals, in order.
std::vector<std::string> SignalNames(const std::vector<config::SignalInfo>& signals);

}  // namespace neurodmc::steptest
