#include "controller/app/loop_builder.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <optional>
#include <utility>

#include "learner/weight_file.h"
#include "tools/config/config_node.h"
#include "tools/config/scenario.h"
#include "tools/process/process_support.h"

namespace neurodmc::controller {

LoopBuilder::LoopBuilder(LoopOptions options) : options_(std::move(options)) {}

std::unique_ptr<LoopInstance> LoopBuilder::Build(const LoopSpec& spec) {
  const std::string& loop_id = spec.loop_id;
  const config::Scenario scenario = config::LoadScenario(spec.scenario);
  const auto model = config::BuildModel(scenario);
  const auto kind = options_.kind == "dmc"     ? config::ControllerKind::kDmc
                    : options_.kind == "ffdmc" ? config::ControllerKind::kFeedforwardDmc
                                               : config::ControllerKind::kNeuralDmc;
  NeuralDmc controller = config::BuildController(scenario, model, kind);
  const std::string weights = ForLoop(options_.weights, loop_id);
  if (!weights.empty() && controller.has_learner()) {
    learner::Mlp loaded = learner::LoadWeights(weights);
    const auto& expected = controller.learner().network();
    if (loaded.layer_sizes() != expected.layer_sizes() ||
        loaded.has_bias() != expected.has_bias()) {
      throw config::ConfigError(weights, "layer_sizes",
                                "the weights do not fit the scenario's network");
    }
    controller.mutable_learner().mutable_network() = std::move(loaded);
    spdlog::info("loop '{}': weights loaded from {}", loop_id, weights);
  }
  std::optional<ClockedInputs> clocked;
  if (options_.clocked) {
    // The DMC's model is sampled at the plant file's sample time: that is the control period.
    const double period = options_.period > 0.0
                              ? options_.period
                              : scenario.plant.sample_time *
                                    process::SecondsPerTimeUnit(scenario.plant.time_unit) /
                                    options_.time_scale;
    if (period_s_ > 0.0 && std::abs(period - period_s_) > 1e-9 * period) {
      throw config::ConfigError(spec.scenario, "plant.sample_time",
                                "clocked loops of one process share one period");
    }
    period_s_ = period;
    const double both = options_.max_age > 0.0 ? options_.max_age : 2.0 * period;
    clocked.emplace(scenario.plant.num_outputs(), scenario.plant.num_disturbances(),
                    options_.max_measurement_age > 0.0 ? options_.max_measurement_age : both,
                    options_.max_disturbance_age > 0.0 ? options_.max_disturbance_age : both);
  }
  LoopSettings settings{loop_id,
                        ForLoop(options_.checkpoint, loop_id),
                        options_.checkpoint_every,
                        scenario.learner.seed,
                        scenario.learner.initial_weight_scale,
                        options_.standby};
  if (!settings.checkpoint.empty() && controller.has_learner()) {
    // The first checkpoint, now: a path that cannot be written stops the controller here,
    // before it joins the domain, not after a run whose weights are then lost.
    try {
      learner::SaveWeights(controller.learner().network(), settings.checkpoint);
    } catch (const std::runtime_error& e) {
      throw config::ConfigError(settings.checkpoint, "", std::string("--checkpoint: ") + e.what());
    }
  }
  ControllerNode node(std::move(controller), !options_.no_learning, scenario.operating_point);
  const OperatingPoint& point = node.operating_point();
  spdlog::info("loop '{}': {} mode, operating point CVs {}, MVs {}, disturbances {}", loop_id,
               options_.clocked ? "clocked" : "triggered",
               point.capture_outputs ? "captured at start"
                                     : fmt::format("{}", fmt::join(point.outputs, ", ")),
               fmt::format("{}", fmt::join(point.inputs, ", ")),
               point.capture_disturbances ? "captured at start"
                                          : fmt::format("{}", fmt::join(point.disturbances, ", ")));
  return std::make_unique<LoopInstance>(std::move(settings), std::move(node), std::move(clocked));
}

}  // namespace neurodmc::controller
