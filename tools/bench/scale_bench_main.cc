// neurodmc-bench-scale: what one controller process costs as it hosts more loops.
//
//   this process: N simulated Wood-Berry plants ──Measurement/Disturbance (loop i)──┐
//                 Reader<ControlAction> ←────────── neurodmc-controller --loop × N ←─┘
//
// For each size N (default 1, 8, 64) it starts one neurodmc-controller serving N loops (one
// DMC + network each, learning online), and every --period seconds of wall clock it advances
// each plant with its latest control and publishes its sample (real time, all loops at once,
// as N plants on one clock would). Measured over --seconds after a warm-up:
// - the controller's CPU (user + system, from /proc/PID/stat) as a share of one core, and
//   per loop-sample;
// - the round trip per sample: from just before Measurement(k) of loop i is written to the
//   moment the ControlAction answering it reaches this process (p50, p99, max). With N loops
//   published in a burst, a loop late in the burst waits for those before it: that wait is
//   part of the cost of hosting many loops, and the percentiles show it.
// stdout: one JSON object; stderr: progress. The controller is ended by PID.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"
#include "idl/wire_vector.h"
#include "plant/app/run_schedule.h"
#include "tools/config/plant_file.h"
#include "tools/config/plant_scenario.h"
#include "tools/process/child_process.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  std::vector<int> sizes{1, 8, 64};
  double period = 1.0;
  double seconds = 20.0;
  int warmup = 3;
  std::string scenario = std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/wood_berry.yaml";
};

// User + system CPU seconds of a process so far.
double CpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto close = text.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return 0.0;
  std::istringstream fields(text.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto at = static_cast<std::size_t>(p * static_cast<double>(values.size() - 1) + 0.5);
  return values[std::min(at, values.size() - 1)];
}

// One simulated plant of the benchmark.
struct BenchLoop {
  std::string id;
  std::unique_ptr<neurodmc::plant::Plant> plant;
  Eigen::VectorXd u;  // absolute, the latest control
  std::uint64_t answered = 0;
  bool any_answer = false;
  std::vector<Clock::time_point> sent;  // per sequence number
};

nlohmann::json RunSize(const Options& options, int size, int domain) {
  const neurodmc::config::PlantScenario scenario = neurodmc::config::LoadPlantScenario(options.scenario);
  const auto steady = neurodmc::config::SteadyStateOf(scenario.plant);
  neurodmc::plant::RunSchedule schedule(scenario, neurodmc::plant::PatternKind::kTraining, "");
  const auto periods = static_cast<std::size_t>(options.warmup + options.seconds / options.period + 0.5);

  std::vector<BenchLoop> loops(static_cast<std::size_t>(size));
  std::vector<std::string> argv{
      (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "neurodmc-controller").string(),
      "--config", options.scenario, "--domain", std::to_string(domain), "--log-level", "warn"};
  for (int i = 0; i < size; ++i) {
    BenchLoop& loop = loops[static_cast<std::size_t>(i)];
    loop.id = "bench-" + std::to_string(i);
    loop.plant = neurodmc::config::MakePlant(scenario.plant);
    loop.u = steady.inputs;
    loop.sent.resize(periods);
    argv.insert(argv.end(), {"--loop", loop.id});
  }
  std::mutex mutex;
  std::vector<double> rtt_us;
  std::atomic<bool> measuring{false};

  neurodmc::dds::Participant participant(domain, {"", neurodmc::dds::kParticipantProfile,
                                                  "neurodmc-bench-scale", ""});
  neurodmc::dds::TypedWriter<neurodmc::Measurement> measurement_writer(participant);
  neurodmc::dds::TypedWriter<neurodmc::Disturbance> disturbance_writer(participant);
  neurodmc::dds::ReaderOptions<neurodmc::ControlAction> on_control;
  on_control.on_sample = [&](const neurodmc::ControlAction& action, const auto&) {
    const Clock::time_point now = Clock::now();
    const std::string id = action.loop_id().to_string();
    std::lock_guard<std::mutex> lock(mutex);
    const auto at = std::find_if(loops.begin(), loops.end(), [&](const BenchLoop& l) { return l.id == id; });
    if (at == loops.end() || action.sequence_number() >= at->sent.size()) return;
    at->u = neurodmc::dds::FromWire(action.u());
    at->answered = action.sequence_number();
    at->any_answer = true;
    if (measuring.load()) {
      rtt_us.push_back(std::chrono::duration<double, std::micro>(now - at->sent[action.sequence_number()]).count());
    }
  };
  neurodmc::dds::TypedReader<neurodmc::ControlAction> control_reader(participant, std::move(on_control));

  neurodmc::process::ChildProcess controller(argv);
  if (!measurement_writer.WaitForMatch(std::chrono::seconds(20)) ||
      !disturbance_writer.WaitForMatch(std::chrono::seconds(20)) ||
      !control_reader.WaitForMatch(std::chrono::seconds(20))) {
    throw std::runtime_error("the controller did not appear on domain " + std::to_string(domain));
  }
  neurodmc::Measurement measurement;
  neurodmc::Disturbance disturbance;
  double cpu_start = 0.0;
  Clock::time_point wall_start;
  std::cerr << "  " << size << " loop(s): ";
  Clock::time_point next = Clock::now();
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.period));
  for (std::size_t k = 0; k < periods; ++k) {
    if (k == static_cast<std::size_t>(options.warmup)) {
      cpu_start = CpuSeconds(controller.pid());
      wall_start = Clock::now();
      measuring.store(true);
    }
    const auto& now = schedule.Cycle(static_cast<int>(k / static_cast<std::size_t>(schedule.cycle_samples())));
    const int row = static_cast<int>(k % static_cast<std::size_t>(schedule.cycle_samples()));
    const Eigen::VectorXd d = now.disturbance.row(row).transpose();
    for (BenchLoop& loop : loops) {
      Eigen::VectorXd u;
      {
        std::lock_guard<std::mutex> lock(mutex);
        u = loop.u;
      }
      if (k > 0 && loop.plant->Advance(u - steady.inputs, d) != neurodmc::plant::AdvanceStatus::kOk) {
        throw std::runtime_error("the plant of " + loop.id + " failed");
      }
      measurement.loop_id(loop.id);
      disturbance.loop_id(loop.id);
      measurement.sequence_number(k);
      disturbance.sequence_number(k);
      measurement.sample_time(3.0 * static_cast<double>(k));
      disturbance.sample_time(3.0 * static_cast<double>(k));
      neurodmc::dds::ToWire(steady.disturbances + d, &disturbance.values());
      neurodmc::dds::ToWire(steady.outputs + loop.plant->output(), &measurement.values());
      {
        std::lock_guard<std::mutex> lock(mutex);
        loop.sent[k] = Clock::now();
      }
      if (!disturbance_writer.Write(disturbance) || !measurement_writer.Write(measurement)) {
        throw std::runtime_error("a write failed for " + loop.id);
      }
    }
    std::cerr << "." << std::flush;
    next += period;
    std::this_thread::sleep_until(next);
  }
  const double cpu = CpuSeconds(controller.pid()) - cpu_start;
  const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
  measuring.store(false);
  controller.Stop();
  std::cerr << "\n";

  std::lock_guard<std::mutex> lock(mutex);
  const double loop_samples = static_cast<double>(size) * (static_cast<double>(periods) - options.warmup);
  std::size_t unanswered = 0;
  for (const BenchLoop& loop : loops) {
    if (!loop.any_answer || loop.answered + 1 < periods) ++unanswered;
  }
  return {{"loops", size},
          {"period_s", options.period},
          {"loop_samples", loop_samples},
          {"round_trips", rtt_us.size()},
          {"loops_missing_answers", unanswered},
          {"controller_cpu_percent_of_one_core", 100.0 * cpu / wall},
          {"controller_cpu_us_per_loop_sample", 1e6 * cpu / loop_samples},
          {"rtt_p50_us", Percentile(rtt_us, 0.50)},
          {"rtt_p99_us", Percentile(rtt_us, 0.99)},
          {"rtt_max_us", Percentile(rtt_us, 1.0)}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"neurodmc-bench-scale: CPU and round trip of one neurodmc-controller process "
               "hosting 1, 8, 64 loops at a fixed period, against simulated Wood-Berry plants."};
  Options options;
  app.add_option("--sizes", options.sizes, "loops per controller process")->capture_default_str();
  app.add_option("--period", options.period, "seconds between samples of every loop")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--seconds", options.seconds, "measured seconds per size")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--warmup", options.warmup, "periods before measuring")->capture_default_str();
  app.add_option("--scenario", options.scenario, "the loops' scenario")->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  try {
    nlohmann::json results = nlohmann::json::array();
    const int domain = 100 + static_cast<int>(getpid() % 120);
    std::cerr << "neurodmc-bench-scale on domain " << domain << ", one sample per loop every "
              << options.period << " s, " << options.seconds << " s measured per size\n";
    for (int size : options.sizes) results.push_back(RunSize(options, size, domain));
    std::cout << nlohmann::json{{"benchmark", "scale"}, {"results", results}}.dump(2) << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "neurodmc-bench-scale: " << e.what() << "\n";
    return 1;
  }
}
