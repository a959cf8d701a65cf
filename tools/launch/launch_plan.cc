#include "tools/launch/launch_plan.h"

#include <filesystem>

#include "tools/process/process_support.h"

namespace neurodmc::launch {

namespace fs = std::filesystem;

LaunchPlan MakeLaunchPlan(const LaunchOptions& options, const config::Scenario& scenario,
                          const std::string& binary_dir, int pid) {
  LaunchPlan plan;
  plan.plant_name = scenario.plant.name;
  plan.loop_id = options.loop_id;
  plan.domain = options.domain >= 0 ? options.domain : 1 + pid % 230;
  plan.cycles = options.cycles > 0 ? options.cycles : scenario.training.cycles;
  plan.cycle_samples = scenario.SamplesIn(scenario.training.cycle_duration);
  plan.samples = static_cast<long>(plan.cycles) * plan.cycle_samples;
  plan.lockstep = options.lockstep;
  plan.time_scale = options.time_scale;
  const fs::path out = fs::absolute(options.out);
  plan.out = out.string();
  plan.weights = (out / "weights.txt").string();
  plan.ready_file = (out / "monitor.ready").string();
  plan.controller_log = (out / "controller.log").string();
  plan.plant_log = (out / "plant.log").string();

  if (options.secure) {
    plan.keystore = (out / "keystore").string();
    plan.plant_enclave = (out / "keystore" / "plant").string();
    plan.controller_enclave = (out / "keystore" / "controller").string();
    plan.monitor_enclave = (out / "keystore" / "monitor").string();
  }

  const std::vector<std::string> common{"--domain",  std::to_string(plan.domain),
                                        "--loop-id", options.loop_id,
                                        "--config",  fs::absolute(options.scenario).string()};
  auto command = [&](const std::string& binary, const std::vector<std::string>& extra,
                     const std::string& enclave) {
    std::vector<std::string> argv{(fs::path(binary_dir) / binary).string()};
    argv.insert(argv.end(), common.begin(), common.end());
    argv.insert(argv.end(), extra.begin(), extra.end());
    if (!enclave.empty()) argv.insert(argv.end(), {"--security", enclave});
    return argv;
  };
  std::vector<std::string> monitor{"--db",
                                   (out / "log.sqlite").string(),
                                   "--out",
                                   (out / "plots").string(),
                                   "--samples",
                                   std::to_string(plan.samples),
                                   "--cycle-samples",
                                   std::to_string(plan.cycle_samples),
                                   "--ready-file",
                                   plan.ready_file};
  if (!options.dmc_alone_summary.empty()) {
    monitor.insert(monitor.end(),
                   {"--dmc-alone-summary", fs::absolute(options.dmc_alone_summary).string()});
  }
  if (!options.http.empty()) {
    monitor.insert(monitor.end(),
                   {"--http", options.http, "--http-info", (out / "http.json").string()});
    plan.monitor_role = "operator";  // the page's set points and commands are writes
  }
  plan.monitor = command("neurodmc-monitor", monitor, plan.monitor_enclave);
  std::vector<std::string> controller{"--kind", options.kind, "--checkpoint", plan.weights};
  if (!options.weights.empty()) controller.insert(controller.end(), {"--weights", options.weights});
  if (options.realtime) controller.push_back("--realtime");
  plan.controller = command("neurodmc-controller", controller, plan.controller_enclave);
  std::vector<std::string> plant{
      "--cycles", std::to_string(plan.cycles), "--pattern", options.pattern, "--wait-readers", "2"};
  if (options.hold_controls > 0.0) {
    plant.insert(plant.end(), {"--hold-controls", std::to_string(options.hold_controls)});
  }
  for (const std::string& bad : options.bad_readings)
    plant.insert(plant.end(), {"--bad-reading", bad});
  if (options.no_readback) plant.push_back("--no-readback");
  if (options.realtime) plant.push_back("--realtime");
  if (options.lockstep) {
    plant.push_back("--lockstep");
  } else {
    plant.insert(plant.end(), {"--time-scale", std::to_string(options.time_scale)});
  }
  plan.plant = command("neurodmc-plant", plant, plan.plant_enclave);

  // The run's length bounds every wait: its wall-clock duration plus discovery and slack.
  const double period = scenario.plant.sample_time *
                        process::SecondsPerTimeUnit(scenario.plant.time_unit) / options.time_scale;
  plan.run_seconds = options.timeout > 0 ? options.timeout
                                         : 60.0 + static_cast<double>(plan.samples) *
                                                      (options.lockstep ? 0.01 : period) * 2;
  return plan;
}

std::string Headline(const LaunchPlan& plan) {
  return "neurodmc-launch: " + plan.plant_name + ", " + std::to_string(plan.cycles) +
         " cycles of " + std::to_string(plan.cycle_samples) + " samples, " +
         (plan.lockstep ? std::string("lockstep")
                        : "real time ×" + std::to_string(static_cast<long>(plan.time_scale))) +
         ", domain " + std::to_string(plan.domain) +
         (plan.keystore.empty() ? std::string() : ", secured (DDS Security)") + ", results in " +
         plan.out;
}

std::string ResultsText(const LaunchPlan& plan) {
  const fs::path out(plan.out);
  return "\nlog:      " + (out / "log.sqlite").string() +
         "\nplots:    " + (out / "plots").string() + "/*.png\nweights:  " + plan.weights +
         "\nprocesses: " + plan.out + "/{plant,controller}.log\n";
}

}  // namespace neurodmc::launch
