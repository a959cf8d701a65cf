#include "tools/bench/loop_bench.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <utility>

#include "common/duration.h"
#include "idl/participant.h"
#include "idl/qos.h"
#include "plant/app/plant_runner.h"
#include "plant/app/run_clock.h"
#include "plant/app/run_schedule.h"
#include "plant/app/simulated_plant_source.h"
#include "tools/bench/bench_peer_end.h"
#include "tools/bench/cpu_pinning.h"
#include "tools/bench/echo_source.h"
#include "tools/bench/minimal_ping_pong.h"
#include "tools/bench/process_usage.h"
#include "tools/bench/rtt_summary.h"
#include "tools/bench/udp_qos_file.h"
#include "tools/config/plant_file.h"
#include "tools/config/plant_scenario.h"
#include "tools/keystore/throwaway_keystore.h"
#include "tools/process/child_process.h"
#include "tools/process/process_support.h"
#include "tools/process/transport_options.h"

namespace neurodmc::bench {

namespace {

using Clock = std::chrono::steady_clock;
using process::kExitFailure;
using process::kExitOk;
using process::kExitTimeout;

std::string SelfDirectory() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("cannot find this executable: " + error.message());
  return self.parent_path().string();
}

std::string Describe(process::ChildProcess& child) {
  return child.Finished() ? "exit code " + std::to_string(*child.exit_code()) : "running";
}

// What a peer spent per timed sample (its readers' callbacks, its writes, and whatever else
// its threads did meanwhile: Fast DDS's timers and its own idle loop).
nlohmann::json PerSample(const ProcessUsage& before, const ProcessUsage& after, long samples) {
  const double n = static_cast<double>(samples);
  const auto round2 = [](double v) { return std::round(v * 100.0) / 100.0; };
  return {{"cpu_us_per_sample", round2((after.cpu_us - before.cpu_us) / n)},
          {"context_switches_per_sample",
           round2((after.context_switches - before.context_switches) / n)}};
}

// One series: a lockstep PlantRunner against one peer, its round trips recorded on demand.
class Series {
 public:
  Series(plant::SampleSource& source, BenchPeerEnd& end, plant::RunClock& clock,
         const plant::PlantRunnerOptions& options, long samples)
      : end_(end), runner_(source, end.ports(), clock, options) {
    rtt_us_.reserve(static_cast<std::size_t>(samples));
  }
  // One sample; false when it was not answered (a timeout, a stop, a failed write).
  bool Sample(bool record) {
    const plant::PlantRunStatus status = runner_.Step();
    if (status != plant::PlantRunStatus::kRunning && status != plant::PlantRunStatus::kDone) {
      return false;
    }
    const double rtt = end_.LastRoundTripUs();
    if (rtt > 10000.0) spdlog::debug("sample {}: {:.0f} us", runner_.sample().sequence_number, rtt);
    if (record) rtt_us_.push_back(rtt);
    return true;
  }
  const plant::PlantRunner& runner() const { return runner_; }
  std::uint64_t done() const { return static_cast<std::uint64_t>(runner_.result().applied); }
  const std::vector<double>& rtt_us() const { return rtt_us_; }

 private:
  BenchPeerEnd& end_;
  plant::PlantRunner runner_;
  std::vector<double> rtt_us_;
};

}  // namespace

LoopBench::LoopBench(LoopBenchOptions options) : options_(std::move(options)) {}

int LoopBench::Run(nlohmann::json* out) {
  // Everything that can be wrong with the configuration fails here, before any process.
  const config::PlantScenario scenario = config::LoadPlantScenario(options_.config);
  auto plant = config::MakePlant(scenario.plant);
  plant::RunSchedule schedule(scenario, plant::PatternKind::kTraining);
  const auto steady = config::SteadyStateOf(scenario.plant);

  const int domain =
      options_.domain >= 0 ? options_.domain : 10 + 2 * static_cast<int>(getpid() % 100);
  const int loop_domain = domain, echo_domain = domain + 1, minimal_domain = domain + 2;
  const int secured_domain = domain + 3;
  if (secured_domain > dds::kMaxDomainId) {
    throw std::runtime_error(
        "--domain must leave room for the echo's, the minimal ping-pong's and the secured "
        "loop's domains (at most " +
        std::to_string(dds::kMaxDomainId - 3) + ")");
  }
  const std::string loop_id = "bench-" + std::to_string(getpid());
  const std::string bin = SelfDirectory();
  std::optional<UdpQosFile> udp_qos;  // empty qos: every process finds the shipped file
  if (options_.transport == "udp") {
    udp_qos.emplace(dds::FindQosProfileFile(),
                    (std::filesystem::temp_directory_path() /
                     ("neurodmc-bench-loop-" + std::to_string(getpid()) + "-qos.xml"))
                        .string());
  }
  const std::string qos = udp_qos ? udp_qos->path() : "";
  std::vector<std::string> controller_argv = {
      options_.controller.empty() ? bin + "/neurodmc-controller" : options_.controller,
      "--domain",
      std::to_string(loop_domain),
      "--loop-id",
      loop_id,
      "--config",
      options_.config,
      "--log-level",
      options_.child_log_level};
  std::vector<std::string> echo_argv = {
      options_.echo.empty() ? bin + "/neurodmc-bench-echo" : options_.echo,
      "--domain",
      std::to_string(echo_domain),
      "--loop-id",
      loop_id,
      "--log-level",
      options_.child_log_level};
  if (!qos.empty()) {
    for (auto* argv : {&controller_argv, &echo_argv}) argv->insert(argv->end(), {"--qos", qos});
  }
  // The minimal ping-pong's pong: default QoS and participant, so no --qos.
  const std::vector<std::string> pong_argv = {
      options_.echo.empty() ? bin + "/neurodmc-bench-echo" : options_.echo,
      "--minimal",
      "--domain",
      std::to_string(minimal_domain),
      "--log-level",
      options_.child_log_level};
  if (options_.echo_status) echo_argv.push_back("--status");
  for (const std::string& a : options_.controller_args) controller_argv.push_back(a);
  // The secured loop: the same controller, with an identity, on a domain of its own.
  std::optional<keystore::ThrowawayKeystore> keys;
  std::vector<std::string> secured_argv;
  dds::SecurityFiles plant_identity;
  if (options_.secure) {
    keys.emplace(std::filesystem::temp_directory_path() /
                     ("neurodmc-bench-loop-" + std::to_string(getpid()) + "-keystore"),
                 std::vector<keystore::Identity>{{"controller", "controller"}, {"plant", "plant"}},
                 keystore::ParseProtection(options_.protection));
    plant_identity = process::CheckedSecurityFiles(keys->Enclave("plant"));
    secured_argv = controller_argv;
    secured_argv[2] = std::to_string(secured_domain);  // after "--domain"
    secured_argv.insert(secured_argv.end(), {"--security", keys->Enclave("controller")});
  }

  const BenchCpus cpus = options_.pin ? PinForBench() : BenchCpus{};
  if (options_.pin) {
    if (cpus.pinned()) {
      spdlog::info("pinned: this process on CPU {}, the peers on CPU {}", cpus.plant, cpus.peers);
    } else {
      spdlog::info("fewer than 2 CPUs allowed: not pinned");
    }
  }
  // The peers start while this process makes its participants. Those are deleted before
  // the children are ended (declared after them), on every path: a peer then has no reader
  // left whose acknowledgment it would wait for on its way out.
  const process::ChildOptions child_options{"", cpus.peers, /*end_with_parent=*/true, {}};
  process::ChildProcess controller(controller_argv, child_options);
  process::ChildProcess echo(echo_argv, child_options);
  process::ChildProcess pong(pong_argv, child_options);
  std::optional<process::ChildProcess> secured;
  if (options_.secure) secured.emplace(secured_argv, child_options);
  spdlog::info("started the controller (pid {}), the echo (pid {}) and the minimal pong (pid {})",
               controller.pid(), echo.pid(), pong.pid());
  std::optional<BenchPeerEnd> loop_end, echo_end;
  loop_end.emplace(loop_domain, qos, loop_id, steady.inputs, options_.status_reader);
  // The echo answers with as many values as the measurement has CVs.
  echo_end.emplace(echo_domain, qos, loop_id, Eigen::VectorXd::Zero(plant->num_outputs()),
                   options_.status_reader && options_.echo_status);
  std::optional<MinimalPingPong> ping;
  ping.emplace(minimal_domain, MinimalPingPong::Side::kPing);
  std::optional<BenchPeerEnd> secured_end;
  if (secured) {
    secured_end.emplace(secured_domain, qos, loop_id, steady.inputs, options_.status_reader,
                        plant_identity);
  }
  // Discovery: from the start of the peers to each end's match (secured: the handshakes).
  const Clock::time_point discovery_started = Clock::now();
  std::optional<double> loop_discovery_s, secured_discovery_s;

  spdlog::info("waiting for the controller (domain {}) and the echo (domain {})", loop_domain,
               echo_domain);
  const Clock::time_point discovery_deadline =
      Clock::now() + FromSeconds(options_.discovery_timeout);
  const auto seconds_since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  const auto secured_matched = [&] { return !secured_end || secured_end->Matched(true); };
  while (true) {
    if (!loop_discovery_s && loop_end->Matched(true)) {
      loop_discovery_s = seconds_since(discovery_started);
    }
    if (!secured_discovery_s && secured_end && secured_end->Matched(true)) {
      secured_discovery_s = seconds_since(discovery_started);
    }
    if (loop_end->Matched(true) && echo_end->Matched(false) && ping->Matched() &&
        secured_matched()) {
      break;
    }
    if (secured && secured->Finished()) {
      spdlog::error("the secured controller ended during discovery: {}", Describe(*secured));
      return kExitFailure;
    }
    if (controller.Finished() || echo.Finished() || pong.Finished()) {
      spdlog::error("a peer ended during discovery: controller {}, echo {}, minimal pong {}",
                    Describe(controller), Describe(echo), Describe(pong));
      return kExitFailure;
    }
    if (Clock::now() > discovery_deadline || process::ShutdownSignal::requested()) {
      spdlog::error(
          "discovery incomplete after {} s (controller matched: {}, echo matched: {}, minimal "
          "pong matched: {}, secured controller matched: {})",
          options_.discovery_timeout, loop_end->Matched(true), echo_end->Matched(false),
          ping->Matched(), secured_matched());
      return kExitTimeout;
    }
    process::ShutdownSignal::WaitFor(std::chrono::milliseconds(10));
  }
  spdlog::info("both peers matched");

  // Sample 0 of each series is its handshake (answered, or offered again every second).
  const long total = options_.warmup + options_.samples;
  plant::SimulatedPlantSource loop_source(
      *plant, schedule, {steady.outputs, steady.inputs, steady.disturbances}, {total, 1, 0.0});
  plant::SteadyRunClock clock;
  plant::PlantRunnerOptions run_options;
  run_options.lockstep = true;
  run_options.timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(options_.timeout));
  run_options.log_progress = false;
  run_options.timeout_hint = " (the controller)";
  Series loop(loop_source, *loop_end, clock, run_options, options_.samples);
  plant::PlantSample first;
  first.measurement = steady.outputs;
  first.disturbance = steady.disturbances;
  EchoSource echo_source(loop.runner().sample(), first, total, plant->sample_time());
  run_options.timeout_hint = " (the echo)";
  Series bare(echo_source, *echo_end, clock, run_options, options_.samples);
  // The secured loop runs the same plant under the same pattern as the unsecured one.
  // Its own plant and schedule: a plant's state is its series'.
  auto secured_plant = config::MakePlant(scenario.plant);
  plant::RunSchedule secured_schedule(scenario, plant::PatternKind::kTraining);
  std::optional<plant::SimulatedPlantSource> secured_source;
  std::optional<Series> secured_loop;
  if (secured_end) {
    secured_source.emplace(*secured_plant, secured_schedule,
                           plant::SteadyState{steady.outputs, steady.inputs, steady.disturbances},
                           plant::SimulatedRun{total, 1, 0.0});
    run_options.timeout_hint = " (the secured controller)";
    secured_loop.emplace(*secured_source, *secured_end, clock, run_options, options_.samples);
  }
  const auto secured_sample = [&](bool record) {
    return !secured_loop || secured_loop->Sample(record);
  };
  std::vector<double> minimal_rtt_us;
  minimal_rtt_us.reserve(static_cast<std::size_t>(options_.samples));
  std::uint64_t ping_number = 0;
  const auto minimal = [&](bool record) {
    const std::optional<double> rtt = ping->RoundTrip(++ping_number, run_options.timeout);
    if (rtt && record) minimal_rtt_us.push_back(*rtt);
    return rtt.has_value();
  };

  const auto failed = [&] {
    if (process::ShutdownSignal::requested()) {
      spdlog::warn("interrupted: stopping the peers");
    } else {
      spdlog::error(
          "controller {}, echo {}, minimal pong {}; malformed controls: {} from the "
          "controller, {} from the echo",
          Describe(controller), Describe(echo), Describe(pong),
          loop_end->ports().mailbox().malformed(), echo_end->ports().mailbox().malformed());
    }
    return kExitFailure;
  };
  spdlog::info("warm-up: {} samples each", options_.warmup);
  for (long i = 0; i < options_.warmup; ++i) {
    if (!minimal(false) || !bare.Sample(false) || !loop.Sample(false) || !secured_sample(false)) {
      return failed();
    }
  }
  spdlog::info("measuring {} samples each, alternating in blocks of {}", options_.samples,
               options_.block);
  const Clock::time_point started = Clock::now();
  const ProcessUsage controller_before = ReadProcessUsage(controller.pid());
  const ProcessUsage echo_before = ReadProcessUsage(echo.pid());
  long next_report = options_.samples / 10;
  while (static_cast<long>(loop.rtt_us().size()) < options_.samples) {
    const long block =
        std::min<long>(options_.block, options_.samples - static_cast<long>(loop.rtt_us().size()));
    for (long i = 0; i < block; ++i) {
      if (!minimal(true)) return failed();
    }
    for (long i = 0; i < block; ++i) {
      if (!bare.Sample(true)) return failed();
    }
    for (long i = 0; i < block; ++i) {
      if (!loop.Sample(true)) return failed();
    }
    for (long i = 0; i < block; ++i) {
      if (!secured_sample(true)) return failed();
    }
    if (static_cast<long>(loop.rtt_us().size()) >= next_report) {
      spdlog::info("{}/{} samples", loop.rtt_us().size(), options_.samples);
      next_report += std::max(1L, options_.samples / 10);
    }
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
  const nlohmann::json peer_usage = {
      {"controller",
       PerSample(controller_before, ReadProcessUsage(controller.pid()), options_.samples)},
      {"echo", PerSample(echo_before, ReadProcessUsage(echo.pid()), options_.samples)}};

  // With a status reader: a ControllerStatus must have come for every sample.
  nlohmann::json statuses;
  std::vector<double> compute_us;
  if (loop_end->has_status_reader()) {
    const std::uint64_t loop_statuses =
        loop_end->WaitForStatuses(loop.done(), std::chrono::seconds(5), &compute_us);
    statuses["loop"] = {{"received", loop_statuses}, {"expected", loop.done()}};
    if (echo_end->has_status_reader()) {
      std::vector<double> ignored;
      const std::uint64_t echo_statuses =
          echo_end->WaitForStatuses(bare.done(), std::chrono::seconds(5), &ignored);
      statuses["echo"] = {{"received", echo_statuses}, {"expected", bare.done()}};
    }
    if (loop_statuses != loop.done()) {
      spdlog::error("{} ControllerStatus samples for {} samples", loop_statuses, loop.done());
      return kExitFailure;
    }
  }
  const std::vector<double> secured_rtt_us =
      secured_loop ? secured_loop->rtt_us() : std::vector<double>();
  secured_loop.reset();
  secured_end.reset();
  loop_end.reset();
  echo_end.reset();
  ping.reset();
  const int secured_code = secured ? secured->Stop(std::chrono::seconds(5)) : 0;
  const int controller_code = controller.Stop(std::chrono::seconds(5));
  const int echo_code = echo.Stop(std::chrono::seconds(5));
  const int pong_code = pong.Stop(std::chrono::seconds(5));
  if (controller_code != 0 || echo_code != 0 || pong_code != 0 || secured_code != 0) {
    spdlog::error(
        "a peer did not exit cleanly: controller exit code {}, echo exit code {}, minimal pong "
        "exit code {}, secured controller exit code {}",
        controller_code, echo_code, pong_code, secured_code);
    return kExitFailure;
  }

  nlohmann::json& o = *out;
  o["loop_rtt_us"] = RoundTripSummary(loop.rtt_us());
  o["raw_rtt_us"] = RoundTripSummary(bare.rtt_us());
  const auto round3 = [](double v) { return std::round(v * 1000.0) / 1000.0; };
  o["ratio_p50"] =
      round3(o["loop_rtt_us"]["p50"].get<double>() / o["raw_rtt_us"]["p50"].get<double>());
  o["ratio_p99"] =
      round3(o["loop_rtt_us"]["p99"].get<double>() / o["raw_rtt_us"]["p99"].get<double>());
  // The honest anchor: our loop against the smallest Fast DDS ping-pong (default QoS).
  o["minimal_rtt_us"] = RoundTripSummary(minimal_rtt_us);
  o["ratio_p50_vs_minimal"] =
      round3(o["loop_rtt_us"]["p50"].get<double>() / o["minimal_rtt_us"]["p50"].get<double>());
  o["ratio_p99_vs_minimal"] =
      round3(o["loop_rtt_us"]["p99"].get<double>() / o["minimal_rtt_us"]["p99"].get<double>());
  if (secured) {
    // Security's cost: the secured loop against the same loop unsecured, in the same blocks.
    o["secured_loop_rtt_us"] = RoundTripSummary(secured_rtt_us);
    o["secured_ratio_p50"] = round3(o["secured_loop_rtt_us"]["p50"].get<double>() /
                                    o["loop_rtt_us"]["p50"].get<double>());
    o["secured_ratio_p99"] = round3(o["secured_loop_rtt_us"]["p99"].get<double>() /
                                    o["loop_rtt_us"]["p99"].get<double>());
  }
  const auto round2 = [](double v) { return std::round(v * 100.0) / 100.0; };
  o["discovery_s"] = {{"loop", round2(loop_discovery_s.value_or(-1.0))}};
  if (secured_discovery_s) o["discovery_s"]["secured_loop"] = round2(*secured_discovery_s);
  o["samples"] = options_.samples;
  o["warmup"] = options_.warmup;
  o["block"] = options_.block;
  o["transport"] = options_.transport == "udp" ? "UDPv4 loopback" : "default (SHM + UDPv4)";
  o["echo_publishes_status"] = options_.echo_status;
  o["status_reader"] = options_.status_reader;
  if (!statuses.is_null()) o["statuses"] = statuses;
  if (!compute_us.empty()) o["controller_compute_us"] = RoundTripSummary(compute_us);
  o["pinned"] = cpus.pinned() ? nlohmann::json{{"plant_cpu", cpus.plant}, {"peers_cpu", cpus.peers}}
                              : nlohmann::json(false);
  o["scenario"] = options_.config;
  if (!options_.controller_args.empty()) o["controller_args"] = options_.controller_args;
  o["domains"] = {{"loop", loop_domain}, {"echo", echo_domain}, {"minimal", minimal_domain}};
  if (secured) {
    o["domains"]["secured_loop"] = secured_domain;
    o["secured_protection"] = options_.protection;
  }
  o["elapsed_s"] = std::round(elapsed * 100.0) / 100.0;
  o["peer_usage"] = peer_usage;
  return kExitOk;
}

}  // namespace neurodmc::bench
