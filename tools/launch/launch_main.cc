// neurodmc-launch SCENARIO: the whole closed loop in one command.
//
//   neurodmc-monitor ──┐ (started first, so it records from sample 0; its live view is yours)
//   neurodmc-controller├─ one fresh DDS domain, one loop id
//   neurodmc-plant ────┘ (waits for the controller and the monitor, then runs the pattern)
//
// When the plant is done the monitor exports its log and plots, the controller saves its
// weights, and every process is ended by PID — also on Ctrl-C.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "tools/config/scenario.h"
#include "tools/process/child_process.h"
#include "tools/process/process_support.h"

namespace {

using neurodmc::process::ChildProcess;
namespace fs = std::filesystem;

struct Options {
  std::string scenario;
  int domain = -1;
  std::string loop_id = "loop1";
  bool lockstep = false;
  double time_scale = 36000.0;
  int cycles = 0;
  std::string pattern = "training";
  std::string kind = "neural";
  std::string weights;
  std::string out = "out/launch";
  double timeout = 0.0;
};

std::string BinaryNextToMe(const std::string& name) {
  return (fs::read_symlink("/proc/self/exe").parent_path() / name).string();
}

void PrintSummary(const fs::path& summary_path, const Options& options) {
  std::ifstream in(summary_path);
  if (!in) {
    std::cout << "no summary at " << summary_path << "\n";
    return;
  }
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  if (summary.is_discarded() || !summary.contains("ise_per_cycle")) return;
  std::cout << "\nISE per cycle (loop '" << options.loop_id << "'):\n";
  int cycle = 1;
  for (const auto& ise : summary["ise_per_cycle"]) {
    double total = 0.0;
    std::cout << "  cycle " << cycle++ << ":";
    for (double v : ise) {
      std::cout << " " << v;
      total += v;
    }
    std::cout << "   (total " << total << ")\n";
  }
}

int Run(const Options& options) {
  // Check the scenario before starting anything.
  const neurodmc::config::Scenario scenario = neurodmc::config::LoadScenario(options.scenario);
  const int domain = options.domain >= 0 ? options.domain : 1 + static_cast<int>(getpid() % 230);
  const int cycles = options.cycles > 0 ? options.cycles : scenario.training.cycles;
  const int cycle_samples = scenario.SamplesIn(scenario.training.cycle_duration);
  const long samples = static_cast<long>(cycles) * cycle_samples;
  const fs::path out = fs::absolute(options.out);
  fs::create_directories(out);
  const std::string weights = (out / "weights.txt").string();
  const std::string domain_text = std::to_string(domain);

  std::vector<std::string> common{"--domain", domain_text, "--loop-id", options.loop_id,
                                  "--config", fs::absolute(options.scenario).string()};
  auto with = [&](std::string binary, std::vector<std::string> extra) {
    std::vector<std::string> argv{BinaryNextToMe(binary)};
    argv.insert(argv.end(), common.begin(), common.end());
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  };
  std::cout << "neurodmc-launch: " << scenario.plant.name << ", " << cycles << " cycles of "
            << cycle_samples << " samples, "
            << (options.lockstep ? std::string("lockstep")
                                 : "real time ×" + std::to_string(static_cast<long>(options.time_scale)))
            << ", domain " << domain << ", results in " << out.string() << std::endl;

  const fs::path ready = out / "monitor.ready";
  fs::remove(ready);
  ChildProcess monitor(with("neurodmc-monitor",
                            {"--db", (out / "log.sqlite").string(), "--out", (out / "plots").string(),
                             "--samples", std::to_string(samples), "--cycle-samples",
                             std::to_string(cycle_samples), "--ready-file", ready.string()}));
  std::vector<std::string> controller_args{"--kind", options.kind, "--checkpoint", weights};
  if (!options.weights.empty()) {
    controller_args.insert(controller_args.end(), {"--weights", options.weights});
  }
  ChildProcess controller(with("neurodmc-controller", controller_args),
                          (out / "controller.log").string());
  // The plant starts once the monitor hears the controller: no sample is lost to discovery.
  const auto discovery_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!fs::exists(ready)) {
    if (controller.Finished() || monitor.Finished() ||
        std::chrono::steady_clock::now() > discovery_deadline ||
        neurodmc::process::ShutdownSignal::WaitFor(std::chrono::milliseconds(20))) {
      std::cerr << "the monitor and the controller did not find each other (see " << out.string()
                << "/controller.log)\n";
      return neurodmc::process::kExitTimeout;
    }
  }
  std::vector<std::string> plant_args{"--cycles", std::to_string(cycles), "--pattern",
                                      options.pattern, "--wait-readers", "2"};
  if (options.lockstep) {
    plant_args.push_back("--lockstep");
  } else {
    plant_args.insert(plant_args.end(), {"--time-scale", std::to_string(options.time_scale)});
  }
  ChildProcess plant(with("neurodmc-plant", plant_args), (out / "plant.log").string());

  // The run's length bounds every wait: its wall-clock duration plus discovery and slack.
  const double period = scenario.plant.sample_time *
                        neurodmc::process::SecondsPerTimeUnit(scenario.plant.time_unit) /
                        options.time_scale;
  const double bound = options.timeout > 0 ? options.timeout
                                           : 60.0 + samples * (options.lockstep ? 0.01 : period) * 2;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(bound);
  int status = 0;
  while (!plant.Finished()) {
    if (neurodmc::process::ShutdownSignal::WaitFor(std::chrono::milliseconds(100))) {
      std::cout << "\ninterrupted: stopping every process\n";
      status = 130;
      break;
    }
    // The monitor may finish first (it stops at its sample count); only a failure counts.
    const bool monitor_failed = monitor.Finished() && monitor.Wait(std::chrono::seconds(0)) != 0;
    if (controller.Finished() || monitor_failed) {
      std::cerr << "\na process ended early (see " << out.string() << "/*.log)\n";
      status = 1;
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      std::cerr << "\nthe run did not finish within " << bound << " s\n";
      status = 3;
      break;
    }
  }
  if (status == 0) {
    const int plant_code = plant.Stop();
    if (plant_code != 0) {
      std::cerr << "the plant failed with exit code " << plant_code << " (see " << out.string()
                << "/plant.log)\n";
      status = plant_code;
    }
    // The monitor stops by itself at its sample count, then exports.
    const auto monitor_code = monitor.Wait(std::chrono::seconds(30));
    if (!monitor_code || *monitor_code != 0) status = status ? status : 1;
  }
  plant.Stop();
  monitor.Stop();
  controller.Stop();
  std::cout << "\nlog:      " << (out / "log.sqlite").string() << "\nplots:    "
            << (out / "plots").string() << "/*.png\nweights:  " << weights
            << "\nprocesses: " << (out).string() << "/{plant,controller}.log\n";
  PrintSummary(out / "plots" / "summary.json", options);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"neurodmc-launch: starts the monitor, the controller and the plant of a scenario "
               "on a fresh DDS domain, shows the run, and stops them cleanly by PID."};
  Options options;
  app.add_option("scenario,--config", options.scenario, "scenario YAML")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--domain", options.domain, "DDS domain id (default: from the PID)")
      ->check(CLI::Range(0, 232));
  app.add_option("--loop-id", options.loop_id, "loop id")->capture_default_str();
  app.add_flag("--lockstep", options.lockstep, "deterministic: the plant waits for each control");
  app.add_option("--time-scale", options.time_scale, "real time: simulated seconds per second")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--cycles", options.cycles, "cycles of the pattern (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--pattern", options.pattern, "training, generalization or random")
      ->capture_default_str();
  app.add_option("--kind", options.kind, "neural, dmc or ffdmc")->capture_default_str();
  app.add_option("--weights", options.weights, "start the network from this weight file")
      ->check(CLI::ExistingFile);
  app.add_option("--out", options.out, "folder for the log, plots and weights")->capture_default_str();
  app.add_option("--timeout", options.timeout, "seconds the whole run may take (default: from its length)");
  CLI11_PARSE(app, argc, argv);
  return neurodmc::process::RunProcess("neurodmc-launch", [&] {
    neurodmc::process::ShutdownSignal::Install();
    return Run(options);
  });
}
