#include "tools/steptest/step_test_setup.h"

#include <cstdlib>
#include <stdexcept>

#include "tools/config/config_node.h"

namespace neurodmc::steptest {

namespace {

using config::ConfigError;

Eigen::VectorXd ToVector(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

}  // namespace

std::vector<std::string> SignalNames(const std::vector<config::SignalInfo>& signals) {
  std::vector<std::string> names;
  for (const auto& s : signals) names.push_back(s.name);
  return names;
}

StepTestSetup MakeStepTestSetup(const StepTestRequest& request, const config::Scenario& scenario) {
  StepTestSetup s;
  const config::PlantFile& plant = scenario.plant;
  const int nu = plant.num_inputs();
  const config::ModelSpec& model = scenario.model;
  if (!request.step.empty()) {
    s.plan.step = ToVector(request.step);
  } else if (model.source == config::ModelSpec::Source::kStepTest && model.step.size() >= nu) {
    s.plan.step = model.step.head(nu);  // the scenario's perturbation steps
  } else {
    throw ConfigError("command line", "--step",
                      "give one step per MV (" + std::to_string(nu) + ", in the MVs' units)");
  }
  if (s.plan.step.size() != nu) {
    throw ConfigError("command line", "--step",
                      "need one step per MV (" + std::to_string(nu) + "), got " +
                          std::to_string(s.plan.step.size()));
  }
  s.plan.base = request.base.empty() ? config::SteadyStateOf(plant.inputs) : ToVector(request.base);
  if (s.plan.base.size() != nu) {
    throw ConfigError("command line", "--base",
                      "need one value per MV (" + std::to_string(nu) + "), got " +
                          std::to_string(s.plan.base.size()));
  }
  s.identification.horizon = request.horizon > 0 ? request.horizon : model.horizon;
  if (s.identification.horizon < 1) {
    throw ConfigError("command line", "--horizon", "the scenario gives no model horizon: set one");
  }
  s.identification.identify_disturbances = request.identify_disturbance;
  if (request.smoothing == "auto") {
    s.identification.smoothing = -1.0;
  } else if (request.smoothing == "none") {
    s.identification.smoothing = 0.0;
  } else {
    char* end = nullptr;
    s.identification.smoothing = std::strtod(request.smoothing.c_str(), &end);
    if (end == request.smoothing.c_str() || *end != '\0' || !(s.identification.smoothing >= 0.0)) {
      throw ConfigError("command line", "--smoothing",
                        "expected auto, none or a weight ≥ 0, got '" + request.smoothing + "'");
    }
  }
  if (request.identify_disturbance && plant.num_disturbances() == 0) {
    throw ConfigError("command line", "--identify-disturbance", "the plant has no disturbance");
  }
  s.plan.hold = request.hold > 0 ? request.hold : s.identification.horizon;
  s.plan.repeats = request.repeats;
  s.plan.settle = request.settle >= 0 ? request.settle : s.identification.horizon;
  s.plan.both_directions = request.both_directions;
  try {
    const controller::StepTestPlan plan(s.plan);
    controller::StepTestRecord silent;
    silent.sample_time = plant.sample_time;
    silent.inputs = plan.inputs();
    silent.outputs = Eigen::MatrixXd::Zero(plan.total_samples(), plant.num_outputs());
    silent.disturbances.resize(plan.total_samples(), 0);
    (void)controller::IdentifyStepResponse(silent, {s.identification.horizon, false, 0.0});
  } catch (const std::invalid_argument& e) {
    throw ConfigError("command line", "", e.what());
  }
  return s;
}

}  // namespace neurodmc::steptest
