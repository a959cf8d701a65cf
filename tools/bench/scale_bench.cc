#include "tools/bench/scale_bench.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"
#include "idl/wire_loop_id.h"
#include "idl/wire_vector.h"
#include "plant/app/control_hold.h"
#include "plant/app/run_schedule.h"
#include "tools/bench/process_usage.h"
#include "tools/bench/recorded_rows.h"
#include "tools/bench/rtt_summary.h"
#include "tools/config/plant_file.h"
#include "tools/config/plant_scenario.h"
#include "tools/process/child_process.h"

namespace neurodmc::bench {

namespace {

using Clock = std::chrono::steady_clock;

// One simulated plant of the benchmark.
struct BenchLoop {
  BenchLoop(std::string name, std::unique_ptr<plant::Plant> plant_simulator,
            Eigen::VectorXd initial_u, std::size_t periods)
      : id(std::move(name)),
        simulator(std::move(plant_simulator)),
        control(std::move(initial_u)),
        sent(periods) {}
  std::string id;
  std::unique_ptr<plant::Plant> simulator;
  plant::ControlHold control;           // the absolute u held; guarded by the bench's mutex
  std::vector<Clock::time_point> sent;  // per sequence number; guarded by the bench's mutex
};

}  // namespace

nlohmann::json ScaleBench::RunSize(int size, int domain) const {
  const config::PlantScenario scenario = config::LoadPlantScenario(options_.scenario);
  const auto steady = config::SteadyStateOf(scenario.plant);
  plant::RunSchedule schedule(scenario, plant::PatternKind::kTraining, "");
  const auto periods =
      static_cast<std::size_t>(options_.warmup + options_.seconds / options_.period + 0.5);

  const std::filesystem::path bin = std::filesystem::read_symlink("/proc/self/exe").parent_path();
  std::vector<std::unique_ptr<BenchLoop>> loops;
  // The loop of each id, for the listener: a linear search was 500 string compares per
  // control at 1000 loops, in the thread whose arrival times are measured.
  std::map<std::string, BenchLoop*, std::less<>> by_id;  // found by a view of the wire id
  // The loops are dealt to the controller processes in turn (--processes): one domain, as a
  // site that shards its loops over processes or hosts would run them.
  const int processes = std::max(1, std::min(options_.processes, size));
  const std::vector<std::string> peer_argv =
      options_.echo ? std::vector<std::string>{(bin / "neurodmc-bench-echo").string(),
                                               "--status",
                                               "--domain",
                                               std::to_string(domain),
                                               "--log-level",
                                               "warn"}
                    : std::vector<std::string>{(bin / "neurodmc-controller").string(),
                                               "--config",
                                               options_.scenario,
                                               "--domain",
                                               std::to_string(domain),
                                               "--log-level",
                                               "warn"};
  std::vector<std::vector<std::string>> argvs(static_cast<std::size_t>(processes), peer_argv);
  for (int i = 0; i < size; ++i) {
    loops.push_back(std::make_unique<BenchLoop>(
        "bench-" + std::to_string(i), config::MakePlant(scenario.plant), steady.inputs, periods));
    by_id.emplace(loops.back()->id, loops.back().get());
    argvs[static_cast<std::size_t>(i % processes)].insert(
        argvs[static_cast<std::size_t>(i % processes)].end(), {"--loop", loops.back()->id});
  }
  std::mutex mutex;
  std::vector<double> rtt_us;
  std::atomic<bool> measuring{false};

  dds::Participant participant(domain, {"", dds::kParticipantProfile, "neurodmc-bench-scale", ""});
  dds::TypedWriter<neurodmc::Measurement> measurement_writer(participant);
  dds::TypedWriter<neurodmc::Disturbance> disturbance_writer(participant);
  dds::ReaderOptions<neurodmc::ControlAction> on_control;
  on_control.on_sample = [&](const neurodmc::ControlAction& action, const auto&) {
    const Clock::time_point now = Clock::now();
    std::lock_guard<std::mutex> lock(mutex);
    const auto at = by_id.find(dds::LoopIdView(action.loop_id()));
    if (at == by_id.end() || action.sequence_number() >= at->second->sent.size()) return;
    BenchLoop& loop = *at->second;
    const plant::ControlHold::Verdict verdict =
        loop.control.Put(action.sequence_number(), dds::FromWire(action.u()));
    if (verdict == plant::ControlHold::Verdict::kHeld && measuring.load()) {
      rtt_us.push_back(
          std::chrono::duration<double, std::micro>(now - loop.sent[action.sequence_number()])
              .count());
    }
  };
  dds::TypedReader<neurodmc::ControlAction> control_reader(participant, std::move(on_control));

  std::vector<std::unique_ptr<process::ChildProcess>> controllers;
  for (const std::vector<std::string>& argv : argvs) {
    controllers.push_back(std::make_unique<process::ChildProcess>(argv));
  }
  // The monitor stops by itself once every published sample is recorded and joined with its
  // status (--samples), or --linger seconds after the last one arrived.
  const bool monitored = !options_.monitor_folder.empty();
  const std::string db = options_.monitor_folder + "/loops-" + std::to_string(size) + ".sqlite";
  std::unique_ptr<process::ChildProcess> monitor;
  if (monitored) {
    std::filesystem::create_directories(options_.monitor_folder);
    monitor = std::make_unique<process::ChildProcess>(
        std::vector<std::string>{(bin / "neurodmc-monitor").string(), "--all-loops", "--domain",
                                 std::to_string(domain), "--config", options_.scenario, "--db", db,
                                 "--overwrite", "--no-plots", "--view", "none", "--log-level",
                                 "warn", "--samples", std::to_string(size * periods), "--linger",
                                 "5"},
        options_.monitor_folder + "/monitor-" + std::to_string(size) + ".log");
  }
  // The monitor's from /proc/PID/stat, which keeps the time of threads that have ended
  // (schedstat of the live threads lost some and went below its start).
  const auto monitor_cpu_us = [&] { return monitored ? 1e6 * CpuSeconds(monitor->pid()) : 0.0; };
  // What the controllers used so far, summed: CPU µs (schedstat) and resident MiB.
  const auto cpu_us = [&] {
    double total = 0.0;
    for (const auto& c : controllers) total += ReadProcessUsage(c->pid()).cpu_us;
    return total;
  };
  const auto resident_mib = [&] {
    double total = 0.0;
    for (const auto& c : controllers) total += ResidentMiB(c->pid());
    return total;
  };
  const auto match_timeout = std::chrono::seconds(20 + 5 * processes);
  const int readers = processes + (monitored ? 1 : 0);
  if (!measurement_writer.WaitForMatch(match_timeout, readers) ||
      !disturbance_writer.WaitForMatch(match_timeout, readers) ||
      !control_reader.WaitForMatch(match_timeout, processes)) {
    throw std::runtime_error("the controllers (and monitor) did not appear on domain " +
                             std::to_string(domain));
  }
  // Idle: every loop matched, no sample yet. From the threads' schedstat (nanoseconds): an
  // idle controller uses less than one 10-ms tick of /proc/PID/stat in seconds.
  const double idle_start_us = cpu_us();
  const Clock::time_point idle_wall_start = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(options_.idle_seconds));
  const double idle_percent =
      100.0 * (cpu_us() - idle_start_us) /
      std::chrono::duration<double, std::micro>(Clock::now() - idle_wall_start).count();
  const double idle_mib = resident_mib();

  neurodmc::Measurement measurement;
  neurodmc::Disturbance disturbance;
  double cpu_start = 0.0, monitor_cpu_start = 0.0;
  Clock::time_point wall_start;
  std::cerr << "  " << size << " loop(s): ";
  Clock::time_point next = Clock::now();
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.period));
  const auto cycle_samples = static_cast<std::size_t>(schedule.cycle_samples());
  Eigen::VectorXd u;
  for (std::size_t k = 0; k < periods; ++k) {
    if (k == static_cast<std::size_t>(options_.warmup)) {
      cpu_start = cpu_us() * 1e-6;
      monitor_cpu_start = monitor_cpu_us() * 1e-6;
      wall_start = Clock::now();
      measuring.store(true);
    }
    const auto& now = schedule.Cycle(static_cast<int>(k / cycle_samples));
    const Eigen::VectorXd d = now.disturbance.row(static_cast<int>(k % cycle_samples)).transpose();
    for (const std::unique_ptr<BenchLoop>& loop : loops) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        u = loop->control.u();
      }
      if (k > 0 && loop->simulator->Advance(u - steady.inputs, d) != plant::AdvanceStatus::kOk) {
        throw std::runtime_error("the plant of " + loop->id + " failed");
      }
      measurement.loop_id(loop->id);
      disturbance.loop_id(loop->id);
      measurement.sequence_number(k);
      disturbance.sequence_number(k);
      measurement.sample_time(3.0 * static_cast<double>(k));
      disturbance.sample_time(3.0 * static_cast<double>(k));
      dds::ToWire(steady.disturbances + d, &disturbance.values());
      dds::ToWire(steady.outputs + loop->simulator->output(), &measurement.values());
      {
        std::lock_guard<std::mutex> lock(mutex);
        loop->sent[k] = Clock::now();
      }
      if (!disturbance_writer.Write(disturbance) || !measurement_writer.Write(measurement)) {
        throw std::runtime_error("a write failed for " + loop->id);
      }
    }
    std::cerr << "." << std::flush;
    next += period;
    std::this_thread::sleep_until(next);
  }
  const double cpu = cpu_us() * 1e-6 - cpu_start;
  const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
  const double busy_mib = resident_mib();
  const double monitor_cpu = monitor_cpu_us() * 1e-6 - monitor_cpu_start;
  measuring.store(false);
  nlohmann::json recorded = nullptr;
  if (monitored) {
    // The controllers stay up until the monitor has the statuses of the last samples.
    const Clock::time_point drain_start = Clock::now();
    const std::optional<int> exit_code = monitor->Wait(std::chrono::seconds(60));
    const double drain_s = std::chrono::duration<double>(Clock::now() - drain_start).count();
    if (!exit_code) monitor->Stop();
    recorded = {{"db", db},
                {"published_samples_per_table", size * periods},
                {"distinct_samples_recorded", DistinctSamplesPerTable(db)},
                {"monitor_exit_code", monitor->exit_code().value_or(-1)},
                {"seconds_from_last_sample_to_monitor_exit", drain_s},
                {"monitor_cpu_percent_of_one_core", 100.0 * monitor_cpu / wall}};
  }
  for (const auto& c : controllers) c->Stop();
  std::cerr << "\n";

  std::lock_guard<std::mutex> lock(mutex);
  const double loop_samples =
      static_cast<double>(size) * (static_cast<double>(periods) - options_.warmup);
  std::size_t unanswered = 0;
  nlohmann::json behind = nlohmann::json::object();  // loop → its newest answer, when behind
  for (const std::unique_ptr<BenchLoop>& loop : loops) {
    const auto newest = loop->control.newest();
    if (!newest || *newest + 1 < periods) {
      ++unanswered;
      behind[loop->id] = newest ? nlohmann::json(*newest) : nlohmann::json(nullptr);
    }
  }
  return {{"loops", size},
          {"peer", options_.echo ? "neurodmc-bench-echo --status" : "neurodmc-controller"},
          {"controller_processes", processes},
          {"period_s", options_.period},
          {"loop_samples", loop_samples},
          {"round_trips", rtt_us.size()},
          {"loops_missing_answers", unanswered},
          {"newest_answer_of_loops_behind", behind},
          {"controller_idle_cpu_percent_of_one_core", idle_percent},
          {"controller_cpu_percent_of_one_core", 100.0 * cpu / wall},
          {"controller_rss_mib_idle", idle_mib},
          {"controller_rss_mib", busy_mib},
          {"controller_cpu_us_per_loop_sample", 1e6 * cpu / loop_samples},
          {"rtt_p50_us", NearestRankPercentile(rtt_us, 0.50)},
          {"rtt_p99_us", NearestRankPercentile(rtt_us, 0.99)},
          {"rtt_max_us", NearestRankPercentile(rtt_us, 1.0)},
          {"monitor", recorded}};
}

}  // namespace neurodmc::bench
