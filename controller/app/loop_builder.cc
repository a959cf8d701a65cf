#include "controller/app/loop_builder.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>

#include "controller/app/controller_checkpoint.h"
#include "tools/config/config_node.h"
#include "tools/config/operating_point_reader.h"
#include "tools/config/scenario.h"
#include "tools/process/process_support.h"

namespace neurodmc::controller {

LoopBuilder::LoopBuilder(LoopOptions options) : options_(std::move(options)) {}

// What every loop of one scenario file starts from. A thousand loops of one scenario parsed
// it, built its model, its controller and the controller's loss gains a thousand times: 16 s
// before a 1000-loop controller served (bench-scale).
struct LoopBuilder::Prototype {
  config::Scenario scenario;
  ControllerNode node;
  std::string learner_description;  // config::DescribeLearner's lines; empty without a learner
};

LoopBuilder::~LoopBuilder() = default;

const LoopBuilder::Prototype& LoopBuilder::PrototypeFor(const std::string& scenario_path) {
  if (const auto at = prototypes_.find(scenario_path); at != prototypes_.end()) return *at->second;
  config::Scenario scenario = config::LoadScenario(scenario_path);
  const auto model = config::BuildModel(scenario);
  const auto kind = options_.kind == "dmc"     ? config::ControllerKind::kDmc
                    : options_.kind == "ffdmc" ? config::ControllerKind::kFeedforwardDmc
                                               : config::ControllerKind::kNeuralDmc;
  NeuralDmc controller = config::BuildController(scenario, model, kind);
  // Each learner setting and where it came from: the scenario, the model, a default
  // (learner/LEARNING.md).
  std::string description = controller.has_learner()
                                ? config::DescribeLearner(config::ResolveLearner(scenario, model))
                                : std::string();
  ControllerNode node(std::move(controller), !options_.no_learning, scenario.operating_point,
                      config::ValidRangesOf(scenario.plant), scenario.bad_values);
  auto prototype = std::make_unique<Prototype>(
      Prototype{std::move(scenario), std::move(node), std::move(description)});
  return *prototypes_.emplace(scenario_path, std::move(prototype)).first->second;
}

std::unique_ptr<LoopInstance> LoopBuilder::Build(const LoopSpec& spec) {
  const std::string& loop_id = spec.loop_id;
  const Prototype& prototype = PrototypeFor(spec.scenario);
  const config::Scenario& scenario = prototype.scenario;
  ControllerNode node = prototype.node;  // a copy: the loop's own state from here
  NeuralDmc& controller = node.mutable_controller();
  const std::string weights = ForLoop(options_.weights, loop_id);
  const std::string checkpoint_file = ForLoop(options_.checkpoint, loop_id);
  // --weights: start from those weights (the file must exist), the DMC fresh. Otherwise
  // --checkpoint: resume from it, or start fresh while there is none yet (a controller
  // killed before its first checkpoint comes back on the same command line).
  std::optional<NodeMemory> memory;
  std::string resumed_from;
  if (controller.has_learner()) {
    std::error_code error;
    const bool resume = weights.empty() && !checkpoint_file.empty();
    const bool absent = resume && std::filesystem::status(checkpoint_file, error).type() ==
                                      std::filesystem::file_type::not_found;
    if (absent) {
      spdlog::info("loop '{}': no checkpoint {} yet: starting fresh", loop_id, checkpoint_file);
    } else if (!weights.empty() || resume) {
      const std::string& file = resume ? checkpoint_file : weights;
      Checkpoint loaded = LoadCheckpoint(file);
      const auto& expected = controller.learner().network();
      if (loaded.network.layer_sizes() != expected.layer_sizes() ||
          loaded.network.has_bias() != expected.has_bias()) {
        throw config::ConfigError(file, "layer_sizes",
                                  "the weights do not fit the scenario's network");
      }
      if (resume && loaded.memory && loaded.loop_id != loop_id) {
        throw config::ConfigError(file, "loop",
                                  "the checkpoint is of loop '" + loaded.loop_id + "', not '" +
                                      loop_id + "' (give each loop its own, with {loop})");
      }
      controller.mutable_learner().mutable_network() = std::move(loaded.network);
      controller.ResumeSupervisor();  // the loaded weights are the supervisor's last good ones
      if (resume) {
        memory = std::move(loaded.memory);
        resumed_from = file;
      } else {
        spdlog::info("loop '{}': weights loaded from {}", loop_id, weights);
      }
    }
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
                        options_.standby,
                        {},
                        {}};
  for (const config::SignalInfo& mv : scenario.plant.inputs) settings.mv_names.push_back(mv.name);
  for (const config::SignalInfo& cv : scenario.plant.outputs) settings.cv_names.push_back(cv.name);
  // Half a sample: the standby's answer then still comes before the plant's next sample.
  const double takeover_s = options_.takeover_timeout > 0.0
                                ? options_.takeover_timeout
                                : 0.5 * scenario.plant.sample_time *
                                      process::SecondsPerTimeUnit(scenario.plant.time_unit) /
                                      options_.time_scale;
  settings.takeover_timeout = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(takeover_s));
  if (memory) {
    if (const std::string misfit = MemoryMisfit(*memory, node); !misfit.empty()) {
      throw config::ConfigError(resumed_from, "",
                                "the checkpoint does not fit the scenario: " + misfit);
    }
    node.Restore(*memory);
    if (options_.no_learning) node.set_learning(false);  // this start's command line wins
    spdlog::info(
        "loop '{}': resumed from {} after sample {} ({} samples used; {}, learning {}): the "
        "weights, the DMC's record, the learner's history, the MVs and the counters",
        loop_id, resumed_from,
        memory->last_used ? std::to_string(*memory->last_used) : std::string("none"),
        memory->counters.samples, node.automatic() ? "auto" : "manual",
        node.learning() ? "on" : "off");
  } else if (!resumed_from.empty()) {
    spdlog::info(
        "loop '{}': weights loaded from {} (a version-1 weight file: the DMC starts "
        "fresh)",
        loop_id, resumed_from);
  }
  if (!settings.checkpoint.empty() && node.controller().has_learner()) {
    // The first checkpoint, now: a path that cannot be written stops the controller here,
    // before it joins the domain, not after a run whose weights are then lost.
    try {
      SaveCheckpoint(settings.checkpoint, node.controller().learner().network(), node.memory(),
                     loop_id);
    } catch (const std::runtime_error& e) {
      throw config::ConfigError(settings.checkpoint, "", std::string("--checkpoint: ") + e.what());
    }
  }
  const OperatingPoint& point = node.operating_point();
  spdlog::info("loop '{}': {} mode, operating point CVs {}, MVs {}, disturbances {}", loop_id,
               options_.clocked ? "clocked" : "triggered",
               point.capture_outputs ? "captured at start"
                                     : fmt::format("{}", fmt::join(point.outputs, ", ")),
               fmt::format("{}", fmt::join(point.inputs, ", ")),
               point.capture_disturbances ? "captured at start"
                                          : fmt::format("{}", fmt::join(point.disturbances, ", ")));
  if (node.controller().has_learner()) {
    // The scales the network works in, as the status and the monitor's summary carry them.
    const learner::DisturbanceErrorLearner& learner = node.controller().learner();
    const Eigen::VectorXd& out = learner.spec().output_scale;
    const Eigen::VectorXd& in = learner.bpp().spec().disturbance_scale;
    spdlog::info(
        "loop '{}': network output_scale {} (MV units per unit of tanh output: |U_n| stays "
        "below it), input scale {} (per disturbance)",
        loop_id, fmt::format("{:.6g}", fmt::join(out.data(), out.data() + out.size(), ", ")),
        fmt::format("{:.6g}", fmt::join(in.data(), in.data() + in.size(), ", ")));
    std::istringstream lines(prototype.learner_description);
    for (std::string line; std::getline(lines, line);) {
      spdlog::info("loop '{}': learner {}", loop_id, line);
    }
  }
  return std::make_unique<LoopInstance>(std::move(settings), std::move(node), std::move(clocked));
}

}  // namespace neurodmc::controller
