#include "tools/config/scenario.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "controller/network_effect.h"
#include "learner/feedforward_scales.h"
#include "learner/model_timing.h"
#include "tools/config/bad_values_reader.h"
#include "tools/config/config_node.h"
#include "tools/config/limits_reader.h"
#include "tools/config/operating_point_reader.h"
#include "tools/modeling/plant_step_response.h"

namespace neurodmc::config {

namespace {

// The filtered update's default η (learner/LEARNING.md, "A learning rate that carries over").
constexpr double kDefaultFilteredRate = 0.2;

ModelSpec ReadModel(const ConfigNode& node) {
  ModelSpec spec;
  const std::string source = node["source"].AsString();
  if (source == "transfer_functions") {
    spec.source = ModelSpec::Source::kTransferFunctions;
    spec.file = node["file"].AsPath();
    spec.horizon = node["horizon"].AsPositiveInt();
  } else if (source == "step_test") {
    spec.source = ModelSpec::Source::kStepTest;
    spec.horizon = node["horizon"].AsPositiveInt();
    spec.step = node["step"].AsVector();
    if ((spec.step.array() == 0.0).any()) node["step"].Fail("every step must be non-zero");
  } else if (source == "csv") {
    spec.source = ModelSpec::Source::kCsv;
    spec.file = node["file"].AsPath();
  } else {
    node["source"].Fail("unknown model source '" + source +
                        "' (expected transfer_functions, step_test or csv)");
  }
  return spec;
}

controller::DmcTuning ReadDmc(const ConfigNode& node, const PlantFile& plant) {
  controller::DmcTuning tuning;
  tuning.prediction_horizon = node["prediction_horizon"].AsPositiveInt();
  tuning.control_horizon = node["control_horizon"].AsPositiveInt();
  if (tuning.control_horizon > tuning.prediction_horizon) {
    node["control_horizon"].Fail("must not exceed prediction_horizon (" +
                                 std::to_string(tuning.prediction_horizon) + ")");
  }
  tuning.output_weights = node["output_weights"].AsVector(plant.num_outputs());
  if ((tuning.output_weights.array() <= 0.0).any()) node["output_weights"].Fail("must be > 0");
  tuning.move_suppression = node["move_suppression"].AsVector(plant.num_inputs());
  if ((tuning.move_suppression.array() < 0.0).any()) node["move_suppression"].Fail("must be ≥ 0");
  return tuning;
}

// A factor that must be finite and > 1 (a bound that is a multiple of a reference).
double ReadFactor(const ConfigNode& node, const std::string& name, double fallback) {
  if (!node.Has(name)) return fallback;
  const double value = node[name].AsDouble();
  if (!(value > 1.0)) node[name].Fail("must be > 1");
  return value;
}

double ReadPositive(const ConfigNode& node, const std::string& name, double fallback) {
  return node.Has(name) ? node[name].AsPositiveDouble() : fallback;
}

double ReadNonNegative(const ConfigNode& node, const std::string& name, double fallback) {
  return node.Has(name) ? node[name].AsNonNegativeDouble() : fallback;
}

// learner.supervisor (learner/SUPERVISOR.md); absent keys keep SupervisorSettings' defaults,
// but for the window: @p default_window.
learner::SupervisorSettings ReadSupervisor(const ConfigNode& node, const PlantFile& plant,
                                           int default_window) {
  learner::SupervisorSettings s;
  s.window = default_window;
  s.tracking_best_factor = learner::kScenarioTrackingBestFactor;
  if (!node.IsMap()) node.Fail("must be a map");
  s.enabled = node.GetBool("enabled", s.enabled);
  if (node.Has("window")) {
    s.window = node["window"].AsPositiveInt();
    if (s.window < 2) node["window"].Fail("must be at least 2 samples");
  }
  s.weight_growth_limit = ReadFactor(node, "weight_growth_limit", s.weight_growth_limit);
  s.weight_rms_floor = ReadPositive(node, "weight_rms_floor", s.weight_rms_floor);
  s.weight_rms_limit = ReadPositive(node, "weight_rms_limit", s.weight_rms_limit);
  s.training_rise_factor = ReadFactor(node, "training_rise_factor", s.training_rise_factor);
  s.training_rms_floor = ReadNonNegative(node, "training_rms_floor", s.training_rms_floor);
  s.tracking_factor = ReadFactor(node, "tracking_factor", s.tracking_factor);
  s.tracking_reference = ReadNonNegative(node, "tracking_reference", s.tracking_reference);
  s.tracking_rms_floor = ReadNonNegative(node, "tracking_rms_floor", s.tracking_rms_floor);
  if (node.Has("tracking_best_factor")) {
    s.tracking_best_factor = node["tracking_best_factor"].AsNonNegativeDouble();
    if (s.tracking_best_factor != 0.0 && !(s.tracking_best_factor > 1.0))
      node["tracking_best_factor"].Fail("must be 0 (off) or > 1");
  }
  if (node.Has("tracking_best_windows")) {
    s.tracking_best_windows = node["tracking_best_windows"].AsPositiveInt();
  }
  if (node.Has("cv_scale")) {
    s.cv_scale = node["cv_scale"].AsVector(plant.num_outputs());
    if (!(s.cv_scale.array() > 0.0).all()) node["cv_scale"].Fail("must be > 0");
  }
  return s;
}

LearnerConfig ReadLearner(const ConfigNode& node, const PlantFile& plant, int default_window) {
  LearnerConfig config;
  if (!node.IsMap()) node.Fail("must be a map (an empty one, {}, takes every default)");
  if (node.Has("hidden_layers")) {
    const ConfigNode hidden = node["hidden_layers"];
    config.hidden_layers = hidden.AsIntVector();
    for (std::size_t i = 0; i < config.hidden_layers.size(); ++i) {
      if (config.hidden_layers[i] < 1) hidden.At(i).Fail("a layer needs at least one neuron");
    }
  }
  config.bias = node.GetBool("bias", false);
  if (node.Has("initial_weight_scale")) {
    config.initial_weight_scale = node["initial_weight_scale"].AsNonNegativeDouble();
  }
  if (node.Has("seed")) config.seed = node["seed"].AsSeed();
  if (node.Has("update")) {
    const std::string update = node["update"].AsString();
    if (update == "filtered") {
      config.update = learner::LearnerUpdate::kFiltered;
    } else if (update == "paper") {
      config.update = learner::LearnerUpdate::kPaper;
    } else {
      node["update"].Fail("unknown update '" + update + "' (expected filtered or paper)");
    }
  }
  if (node.Has("learning_rate")) {
    config.learning_rate = node["learning_rate"].AsNonNegativeDouble();
  }
  config.differences = node.GetBool("differences", config.differences);
  if (node.Has("anchor")) config.anchor = node["anchor"].AsNonNegativeDouble();
  if (node.Has("regularization")) {
    config.regularization = node["regularization"].AsPositiveDouble();
  }
  if (node.Has("output_scale")) {
    config.output_scale = node["output_scale"].AsVector(plant.num_inputs());
    if ((config.output_scale.array() <= 0.0).any()) node["output_scale"].Fail("must be > 0");
  }
  if (node.Has("delays")) {
    const ConfigNode delays = node["delays"];
    config.delays = delays.AsIntVector();
    if (config.delays.empty()) delays.Fail("needs at least one delay");
    for (std::size_t i = 0; i < config.delays.size(); ++i) {
      if (config.delays[i] < 0 || (i > 0 && config.delays[i] <= config.delays[i - 1])) {
        delays.At(i).Fail("delays must be ≥ 0 and strictly rising");
      }
    }
  }
  if (node.Has("disturbance_scale")) {
    config.disturbance_scale = node["disturbance_scale"].AsVector(plant.num_disturbances());
    if ((config.disturbance_scale.array() <= 0.0).any())
      node["disturbance_scale"].Fail("must be > 0");
  }
  if (node.Has("disturbance_range")) {
    config.disturbance_range = node["disturbance_range"].AsVector(plant.num_disturbances());
    if ((config.disturbance_range.array() <= 0.0).any())
      node["disturbance_range"].Fail("must be > 0");
  }
  config.supervisor.window = default_window;
  config.supervisor.tracking_best_factor = learner::kScenarioTrackingBestFactor;
  if (node.Has("supervisor")) {
    config.supervisor = ReadSupervisor(node["supervisor"], plant, default_window);
  }
  return config;
}

void RequireSamePlantShape(const ConfigNode& where, const PlantFile& a, const PlantFile& b) {
  if (a.num_outputs() != b.num_outputs() || a.num_inputs() != b.num_inputs() ||
      a.num_disturbances() != b.num_disturbances() || a.sample_time != b.sample_time) {
    where.Fail("'" + b.path + "' does not have the plant's sizes and sample time");
  }
}

}  // namespace

Scenario LoadScenario(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  Scenario scenario;
  static_cast<PlantScenario&>(scenario) = LoadPlantScenario(path);
  scenario.operating_point = root.Has("operating_point")
                                 ? ReadOperatingPoint(root["operating_point"], scenario.plant)
                                 : SteadyStateOperatingPoint(scenario.plant);
  scenario.model = ReadModel(root["model"]);
  scenario.dmc = ReadDmc(root["dmc"], scenario.plant);
  scenario.dmc.feedforward = false;
  if (root.Has("limits")) scenario.dmc.limits = ReadLimits(root["limits"], scenario.plant);
  if (root.Has("bad_values")) {
    scenario.bad_values = ReadBadValues(root["bad_values"], &scenario.plant);
  }
  // The supervisor's windows compare with each other, so one holds a whole training cycle
  // (learner/SUPERVISOR.md); without one, SupervisorSettings' default.
  const int window = scenario.training.cycle_duration > 0.0
                         ? std::max(2, scenario.SamplesIn(scenario.training.cycle_duration))
                         : learner::SupervisorSettings().window;
  if (root.Has("learner")) {
    scenario.learner = ReadLearner(root["learner"], scenario.plant, window);
  }

  if (root.Has("experiments")) {
    const ConfigNode experiments = root["experiments"];
    // Optional: only wb-fault needs it (and says so when it is missing).
    if (experiments.Has("fault")) {
      const ConfigNode fault = experiments["fault"];
      scenario.fault_fraction = fault["fraction"].AsNonNegativeDouble();
      if (scenario.fault_fraction > 1.0) fault["fraction"].Fail("must be in [0, 1]");
      const ConfigNode seeds = fault["seeds"];
      for (std::size_t i = 0; i < seeds.size(); ++i)
        scenario.fault_seeds.push_back(seeds.At(i).AsSeed());
      if (scenario.fault_seeds.empty()) seeds.Fail("needs at least one seed");
    }
    if (experiments.Has("mismatch")) {
      const ConfigNode plant = experiments["mismatch"]["plant"];
      scenario.mismatch_plant = LoadPlantFile(plant.AsPath());
      RequireSamePlantShape(plant, scenario.plant, *scenario.mismatch_plant);
    }
  }
  // Build the model and the controllers once now, so that what does not fit fails at
  // load time, before any work starts.
  const controller::StepResponseModel model = BuildModel(scenario);
  controller::NeuralDmc probe = BuildController(scenario, model, ControllerKind::kFeedforwardDmc);
  if (root.Has("learner")) (void)BuildController(scenario, model, ControllerKind::kNeuralDmc);
  if (!scenario.bad_values.empty()) {
    try {
      probe.mutable_dmc().PrepareDroppedOutputs(scenario.bad_values.Droppable());
    } catch (const std::invalid_argument& e) {
      throw ConfigError(scenario.path, "bad_values", e.what());
    }
  }
  return scenario;
}

controller::StepResponseModel BuildModel(const Scenario& scenario) {
  const PlantFile& plant = scenario.plant;
  const ConfigNode where(YAML::Node(), scenario.path, "model");
  controller::StepResponseModel model;
  switch (scenario.model.source) {
    case ModelSpec::Source::kTransferFunctions: {
      const PlantFile source = LoadPlantFile(scenario.model.file);
      if (!source.transfer_functions) where.Fail("'" + source.path + "' has no transfer functions");
      model = modeling::SampleStepResponse(*source.transfer_functions, plant.sample_time,
                                           scenario.model.horizon);
      break;
    }
    case ModelSpec::Source::kStepTest: {
      if (scenario.model.step.size() != plant.num_inputs() + plant.num_disturbances()) {
        where.Fail("step needs one entry per input and disturbance (" +
                   std::to_string(plant.num_inputs() + plant.num_disturbances()) + ")");
      }
      const auto simulator = MakePlant(plant);
      model =
          modeling::MeasureStepResponse(*simulator, scenario.model.horizon, scenario.model.step);
      break;
    }
    case ModelSpec::Source::kCsv:
      try {
        model = controller::ReadStepResponseCsv(scenario.model.file);
      } catch (const std::runtime_error& e) {
        where.Fail(e.what());
      }
      break;
  }
  if (model.num_outputs() != plant.num_outputs() || model.num_inputs() != plant.num_inputs() ||
      model.num_disturbances() != plant.num_disturbances()) {
    where.Fail("the model is " + std::to_string(model.num_outputs()) + " × (" +
               std::to_string(model.num_inputs()) + " + " +
               std::to_string(model.num_disturbances()) + ") but the plant " +
               std::to_string(plant.num_outputs()) + " × (" + std::to_string(plant.num_inputs()) +
               " + " + std::to_string(plant.num_disturbances()) + ")");
  }
  if (std::abs(model.sample_time - plant.sample_time) > 1e-9 * plant.sample_time) {
    where.Fail("the model's sample time " + std::to_string(model.sample_time) +
               " differs from the plant's " + std::to_string(plant.sample_time));
  }
  if (scenario.dmc.prediction_horizon > model.horizon) {
    where.Fail("the model horizon " + std::to_string(model.horizon) +
               " is shorter than the prediction horizon " +
               std::to_string(scenario.dmc.prediction_horizon));
  }
  return model;
}

namespace {

// The filtered update's A_j (learner/LEARNING.md): the closed-loop effect on Γ(Y − R), then
// √anchor × the open-loop effect on Γ d̂, which pins the network's steady level.
std::vector<Eigen::MatrixXd> FilteredEffect(const Scenario& scenario,
                                            const controller::StepResponseModel& model,
                                            const Eigen::VectorXd& output_scale, double anchor) {
  const std::vector<Eigen::MatrixXd> closed =
      controller::ClosedLoopNetworkEffect(model, scenario.dmc, output_scale);
  const std::vector<Eigen::MatrixXd> open =
      anchor > 0.0 ? controller::NetworkEffect(model, scenario.dmc.output_weights, output_scale)
                   : std::vector<Eigen::MatrixXd>();
  const Eigen::Index ny = model.num_outputs(), nu = model.num_inputs();
  std::vector<Eigen::MatrixXd> effect(std::max(open.size(), closed.size()),
                                      Eigen::MatrixXd::Zero(anchor > 0.0 ? 2 * ny : ny, nu));
  for (std::size_t j = 0; j < closed.size(); ++j) effect[j].topRows(ny) = closed[j];
  for (std::size_t j = 0; j < open.size(); ++j) {
    effect[j].bottomRows(ny) = std::sqrt(anchor) * open[j];
  }
  return effect;
}

}  // namespace

double DefaultLearningRate(learner::LearnerUpdate update) {
  // kFiltered: the fraction of Γ d̂ removed per sample; kPaper: the η that learns stably on
  // Wood-Berry with its hand scales (tools/scenarios/wood_berry.yaml before the defaults).
  return update == learner::LearnerUpdate::kFiltered ? kDefaultFilteredRate : 0.01;
}

ResolvedLearner ResolveLearner(const Scenario& scenario,
                               const controller::StepResponseModel& model) {
  const LearnerConfig& c = scenario.learner;
  const ConfigNode where(YAML::Node(), scenario.path, "learner");
  ResolvedLearner r;
  r.update = c.update;
  r.learning_rate = c.learning_rate.value_or(DefaultLearningRate(c.update));
  r.learning_rate_from = c.learning_rate ? "scenario" : "default";
  r.disturbance_range = c.disturbance_range.size() > 0 ? c.disturbance_range
                                                       : scenario.training.disturbance_amplitude;
  const bool need_range = c.output_scale.size() == 0 || c.disturbance_scale.size() == 0;
  if (need_range && r.disturbance_range.size() != scenario.plant.num_disturbances()) {
    where.Fail(
        "the scales come from the model and the disturbance range, but the scenario declares "
        "no range: set learner.disturbance_range (or experiments.training's "
        "disturbance_amplitude), or set learner.output_scale and learner.disturbance_scale");
  }
  if (need_range) {
    const int horizon = model.horizon;
    try {
      const learner::FeedforwardScales scales = learner::ScalesFromSteadyState(
          model.input_step(horizon), model.disturbance_step(horizon), r.disturbance_range);
      r.output_scale = scales.output_scale;
      r.disturbance_scale = scales.disturbance_scale;
      r.largest_feedforward = scales.largest_feedforward;
    } catch (const std::invalid_argument& e) {
      where.Fail(e.what());
    }
  }
  r.output_scale_from = c.output_scale.size() > 0 ? "scenario" : "model";
  if (c.output_scale.size() > 0) r.output_scale = c.output_scale;
  r.disturbance_scale_from = c.disturbance_scale.size() > 0 ? "scenario" : "range";
  if (c.disturbance_scale.size() > 0) r.disturbance_scale = c.disturbance_scale;
  r.delays_from = c.delays.empty() ? "model" : "scenario";
  r.delays = c.delays.empty() ? learner::DelaysFromModel(model.input_steps, model.disturbance_steps,
                                                         model.num_outputs())
                              : c.delays;
  if (r.update == learner::LearnerUpdate::kFiltered) {
    r.effect_samples =
        static_cast<int>(FilteredEffect(scenario, model, r.output_scale, c.anchor).size());
  }
  return r;
}

std::string DescribeLearner(const ResolvedLearner& r) {
  std::ostringstream out;
  out.precision(4);
  const auto list = [&out](const Eigen::VectorXd& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) out << (i ? " " : "") << v(i);
  };
  out << "update " << (r.update == learner::LearnerUpdate::kFiltered ? "filtered" : "paper");
  if (r.effect_samples > 0) out << " (through " << r.effect_samples << " samples of the model)";
  out << ", learning_rate " << r.learning_rate << " (" << r.learning_rate_from << ")\n";
  out << "output_scale ";
  list(r.output_scale);
  out << " (" << r.output_scale_from;
  if (r.output_scale_from == "model") {
    out << ": 2 x the largest steady-state feedforward ";
    list(r.largest_feedforward);
    out << " over the disturbance range +-";
    list(r.disturbance_range);
  }
  out << ")\ndisturbance_scale ";
  list(r.disturbance_scale);
  out << " (" << r.disturbance_scale_from << ")\ndelays 0.." << r.delays.back() << " ("
      << r.delays.size() << " per disturbance, " << r.delays_from << ")";
  return out.str();
}

learner::DisturbanceErrorLearner BuildLearner(const Scenario& scenario,
                                              const controller::StepResponseModel& model) {
  const LearnerConfig& c = scenario.learner;
  const ResolvedLearner r = ResolveLearner(scenario, model);
  const int nd = scenario.plant.num_disturbances();
  std::vector<int> layers{static_cast<int>(r.delays.size()) * nd};
  layers.insert(layers.end(), c.hidden_layers.begin(), c.hidden_layers.end());
  layers.push_back(scenario.plant.num_inputs());
  learner::Mlp network(layers, c.bias);
  network.InitializeRandom(c.seed, c.initial_weight_scale);
  learner::LearnerSpec spec;
  spec.learning_rate = r.learning_rate;
  spec.output_scale = r.output_scale;
  spec.update = r.update;
  spec.regularization = c.regularization;
  int lookback = 0;
  if (r.update == learner::LearnerUpdate::kFiltered) {
    spec.network_effect = FilteredEffect(scenario, model, r.output_scale, c.anchor);
    spec.tracking_weight = scenario.dmc.output_weights;
    if (c.anchor > 0.0) spec.estimate_weight = std::sqrt(c.anchor) * scenario.dmc.output_weights;
    lookback = static_cast<int>(spec.network_effect.size()) - 1;
  }
  learner::Bpp bpp({r.delays, r.disturbance_scale, lookback, c.differences});
  return learner::DisturbanceErrorLearner(std::move(network), std::move(bpp), std::move(spec));
}

controller::NeuralDmc BuildController(const Scenario& scenario,
                                      const controller::StepResponseModel& model,
                                      ControllerKind kind) {
  controller::DmcTuning tuning = scenario.dmc;
  tuning.feedforward = kind == ControllerKind::kFeedforwardDmc;
  // The core's constructors check their arguments; say which part of the file was wrong.
  try {
    controller::Dmc dmc(model, tuning);
    // The limits are absolute; the in-process loops run in deviations from this point.
    dmc.SetLimitOrigin(scenario.operating_point.inputs, scenario.operating_point.outputs);
    if (kind != ControllerKind::kNeuralDmc) {
      return controller::NeuralDmc(std::move(dmc), std::nullopt);
    }
    try {
      return controller::NeuralDmc(std::move(dmc), BuildLearner(scenario, model),
                                   scenario.learner.supervisor);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(scenario.path, "learner", e.what());
    }
  } catch (const std::invalid_argument& e) {
    throw ConfigError(scenario.path, "dmc", e.what());
  }
}

}  // namespace neurodmc::config
