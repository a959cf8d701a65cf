// neurodmc-bench-loop: the closed-loop round trip over DDS, against a bare DDS ping-pong.
//
//   this process (the plant)                              child processes
//   Plant::Advance(u, d) → y ─→ Writer<Disturbance>(k) ─┐
//                             Writer<Measurement>(k)  ─┼─→ neurodmc-controller (domain A)
//   Reader<ControlAction>(k) ←─────────────────────────┘    Dmc + Mlp, learning online
//
//   the same messages            ─→ Writer<Disturbance>, Writer<Measurement> ─→ neurodmc-bench-echo
//   Reader<ControlAction>(k) ←───────────────────────────────────────────────┘  (domain B)
//
// One round trip is timed from just before Measurement(k) is written to the moment the
// ControlAction answering k reaches this process's reader listener (steady_clock), so it
// holds the transport both ways, the controller's pairing, its DMC + network step (with
// learning) and its writes. The echo peer answers the same pair with a ControlAction of
// the same sizes from inside its listener and computes nothing: the ratio of the medians is
// what the controller process costs on top of Fast DDS.
//
// What is fair: the bare ping-pong is the control path alone (Measurement + Disturbance
// out, ControlAction back, the same sizes, topics, QoS profiles and participant profile).
// The controller's ControllerStatus write is part of what the controller process costs, so
// by default the echo does not publish one and the ratio charges the controller for it.
// --echo-status makes the echo publish one too (the like-for-like comparison), and
// --status-reader subscribes to the statuses as a monitor would (and checks that every
// sample got one).
//
// Both peers run at once, each on a domain of its own, and are driven alternately in
// blocks of samples (after a warm-up of each), so drifts in the load of a noisy machine
// fall on both series alike. By default this process is pinned to one CPU and both peers
// to another (--no-pin: the scheduler decides): unpinned, each peer process keeps the
// placement it happened to get for the whole run, and on 2 cores that alone moved the
// ratio by ±15 % from run to run. The loop is a real lockstep closed loop: the scenario's
// plant (Wood-Berry: 2 CVs, 2 MVs, 1 disturbance) is advanced with each control received,
// under the scenario's training disturbance pattern.
//
// stdout: one JSON object; stderr: progress. The children are ended by PID (SIGTERM, a
// bounded wait, then SIGKILL) on every exit path.
#include <signal.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "idl/participant.h"
#include "idl/qos.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"
#include "idl/wire_vector.h"
#include "plant/app/run_schedule.h"
#include "tools/config/plant_file.h"
#include "tools/config/plant_scenario.h"
#include "tools/process/process_support.h"

namespace {

using Clock = std::chrono::steady_clock;
using neurodmc::process::kExitFailure;
using neurodmc::process::kExitOk;
using neurodmc::process::kExitTimeout;

struct Options {
  long samples = 20000;
  long warmup = 1000;
  long block = 500;
  std::string config = std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/wood_berry.yaml";
  int domain = -1;
  std::string transport = "default";
  bool echo_status = false;
  bool status_reader = false;
  bool pin = true;
  double timeout = 10.0;
  double discovery_timeout = 20.0;
  std::string controller;
  std::vector<std::string> controller_args;
  std::string echo;
  std::string log_level = "info";
  std::string child_log_level = "warn";
};

std::chrono::nanoseconds Seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

std::string SelfDirectory() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("cannot find this executable: " + error.message());
  return self.parent_path().string();
}

// A child process started with fork/exec and ended by its PID: SIGTERM, a bounded wait,
// then SIGKILL. The destructor does it, so every exit path ends the child.
class ChildProcess {
 public:
  // @p cpu: pin the child to this CPU (-1: leave it to the scheduler).
  ChildProcess(std::string name, const std::vector<std::string>& argv, int cpu = -1)
      : name_(std::move(name)) {
    if (access(argv.at(0).c_str(), X_OK) != 0) {
      throw std::runtime_error(name_ + ": no executable at " + argv[0] +
                               " (build it, or pass its path)");
    }
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const pid_t parent = getpid();
    cpu_set_t cpus;
    CPU_ZERO(&cpus);
    if (cpu >= 0) CPU_SET(cpu, &cpus);
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error(name_ + ": cannot fork: " + std::strerror(errno));
    if (pid_ == 0) {
      // Only async-signal-safe calls until exec. Should this process die without ending
      // its children (kill -9, a test's timeout), the kernel sends them SIGTERM.
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != parent) _exit(127);
      if (cpu >= 0 && sched_setaffinity(0, sizeof cpus, &cpus) != 0) _exit(126);
      execv(args[0], args.data());
      _exit(127);
    }
    how_ = "running";
    spdlog::info("started {} (pid {})", name_, pid_);
  }
  ~ChildProcess() { Stop(std::chrono::seconds(5)); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Whether the child is still running; if not, its exit is recorded.
  bool Running() {
    if (pid_ < 0) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      Record(status);
      return false;
    }
    return true;
  }

  // Ends the child (if it runs) and returns how it ended, e.g. "exit 0".
  std::string Stop(std::chrono::milliseconds timeout) {
    if (!Running()) return how_;
    kill(pid_, SIGTERM);
    const Clock::time_point deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      if (!Running()) return how_;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    spdlog::warn("{} (pid {}) did not stop within {} ms of SIGTERM: SIGKILL (run `fastdds shm "
                 "clean` if it left segments in /dev/shm)", name_, pid_, timeout.count());
    kill(pid_, SIGKILL);
    int status = 0;
    if (waitpid(pid_, &status, 0) == pid_) Record(status);
    pid_ = -1;
    return how_;
  }

  const std::string& how() const { return how_; }
  bool exited_ok() const { return how_ == "exit 0"; }
  pid_t pid() const { return pid_; }

 private:
  void Record(int status) {
    how_ = WIFEXITED(status)     ? "exit " + std::to_string(WEXITSTATUS(status))
           : WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                 : "status " + std::to_string(status);
    if (!exited_ok()) spdlog::warn("{} (pid {}) ended: {}", name_, pid_, how_);
    pid_ = -1;
  }

  std::string name_;
  pid_t pid_ = -1;
  std::string how_ = "not started";
};

// What a process has used so far, summed over its threads (from /proc): CPU time and
// context switches. For the report only; zeros if /proc cannot be read.
struct ProcessUsage {
  double cpu_us = 0.0;
  double context_switches = 0.0;
};

ProcessUsage ReadUsage(pid_t pid) {
  ProcessUsage usage;
  std::error_code error;
  const std::filesystem::path tasks = "/proc/" + std::to_string(pid) + "/task";
  for (const auto& task : std::filesystem::directory_iterator(tasks, error)) {
    double on_cpu_ns = 0.0;
    if (std::ifstream(task.path() / "schedstat") >> on_cpu_ns) usage.cpu_us += on_cpu_ns / 1000.0;
    std::ifstream status(task.path() / "status");
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("voluntary_ctxt_switches:", 0) == 0 ||
          line.rfind("nonvoluntary_ctxt_switches:", 0) == 0) {
        usage.context_switches += std::stod(line.substr(line.find(':') + 1));
      }
    }
  }
  return usage;
}

// A file removed when it goes out of scope.
struct TempFile {
  std::string path;
  ~TempFile() {
    if (!path.empty()) std::remove(path.c_str());
  }
};

// The QoS file for --transport udp: the shipped file with the UDPv4-only participant
// profile renamed to the default one, so that every process (they all create
// kParticipantProfile) uses UDP loopback instead of shared memory.
std::string MakeUdpQosFile(const std::string& path) {
  std::ifstream in(neurodmc::dds::FindQosProfileFile());
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const auto rename = [&](const std::string& from, const std::string& to) {
    const std::size_t at = xml.find(from);
    if (at == std::string::npos) throw std::runtime_error("the QoS file lacks " + from);
    xml.replace(at, from.size(), to);
  };
  const std::string quote = "\"";
  rename("profile_name=" + quote + neurodmc::dds::kParticipantProfile + quote,
         "profile_name=" + quote + "neurodmc_participant_shm_unused" + quote);
  rename("profile_name=" + quote + neurodmc::dds::kParticipantUdpProfile + quote,
         "profile_name=" + quote + neurodmc::dds::kParticipantProfile + quote);
  std::ofstream(path) << xml;
  return path;
}

// The control answering one sample, and when it arrived. Filled by the reader listener.
class ControlMailbox {
 public:
  void Put(const neurodmc::ControlAction& action, Clock::time_point arrival) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (latest_ && action.sequence_number() <= *latest_) return;  // a repeat or an old one
      latest_ = action.sequence_number();
      arrival_ = arrival;
      u_.assign(action.u().begin(), action.u().end());
    }
    arrived_.notify_one();
  }

  // Waits until the control answering `sequence` has come; false on timeout or a stop request.
  bool WaitFor(std::uint64_t sequence, std::chrono::nanoseconds timeout, Clock::time_point* arrival,
               std::vector<double>* u) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool got = arrived_.wait_for(lock, timeout, [&] {
      return (latest_ && *latest_ >= sequence) || neurodmc::process::ShutdownSignal::requested();
    });
    if (!got || !latest_ || *latest_ != sequence) return false;
    *arrival = arrival_;
    u->assign(u_.begin(), u_.end());
    return true;
  }

 private:
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::optional<std::uint64_t> latest_;
  Clock::time_point arrival_;
  std::vector<double> u_;
};

// This process's end of one peer: its own participant on the peer's domain.
class PlantEnd {
 public:
  // @p status_reader: also subscribe to the peer's ControllerStatus, as a monitor would.
  PlantEnd(std::string name, int domain, const std::string& qos, const std::string& loop_id,
           bool status_reader)
      : name_(std::move(name)),
        participant_(domain, {qos, neurodmc::dds::kParticipantProfile, "neurodmc-bench-loop", ""}),
        control_reader_(participant_, ControlOptions(loop_id, &mailbox_)),
        measurement_writer_(participant_),
        disturbance_writer_(participant_),
        setpoint_writer_(participant_) {
    measurement_.loop_id(loop_id);
    disturbance_.loop_id(loop_id);
    setpoint_.loop_id(loop_id);
    if (status_reader) {
      neurodmc::dds::ReaderOptions<neurodmc::ControllerStatus> on_status;
      on_status.on_sample = [this, loop_id](const neurodmc::ControllerStatus& status, const auto&) {
        if (status.loop_id() != loop_id) return;
        std::lock_guard<std::mutex> lock(status_mutex_);
        ++statuses_;
        compute_us_.push_back(status.compute_time_us());
      };
      status_reader_.emplace(participant_, std::move(on_status));
    }
  }

  // Whether this side has matched the peer's endpoints (the set point reader too, if the
  // peer has one).
  bool Matched(bool setpoint) const {
    return measurement_writer_.matched_readers() > 0 && disturbance_writer_.matched_readers() > 0 &&
           control_reader_.matched_writers() > 0 &&
           (!setpoint || setpoint_writer_.matched_readers() > 0) &&
           (!status_reader_ || status_reader_->matched_writers() > 0);
  }

  // With a status reader: waits (bounded) until @p expected statuses have come, and returns
  // how many did and the compute times they reported.
  std::uint64_t WaitForStatuses(std::uint64_t expected, std::chrono::nanoseconds timeout,
                                std::vector<double>* compute_us) {
    const Clock::time_point deadline = Clock::now() + timeout;
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(status_mutex_);
        if (statuses_ >= expected || Clock::now() > deadline) {
          *compute_us = compute_us_;
          return statuses_;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  bool has_status_reader() const { return status_reader_.has_value(); }

  // Whether the peer's side has matched ours too, which this side's match does not prove:
  // a sample that reaches a reader before it knows the writer is dropped and only resent
  // after the writer's next heartbeat (3 s by default). So Disturbance(k) is written once
  // (a disturbance alone triggers no answer, and Exchange(k) writes it again: the latest of
  // a sequence number wins, in the controller and the echo alike), and the set point if
  // given; Acknowledged() then tells when the peer has them.
  bool StartHandshake(std::uint64_t k, const Eigen::VectorXd& d, const Eigen::VectorXd* r) {
    disturbance_.sequence_number(k);
    disturbance_.sample_time(0.0);
    neurodmc::dds::ToWire(d, &disturbance_.values());
    handshake_setpoint_ = r != nullptr;
    if (r != nullptr) {
      setpoint_.sample_time(0.0);
      neurodmc::dds::ToWire(*r, &setpoint_.values());
      if (!setpoint_writer_.Write(setpoint_)) return false;
    }
    return disturbance_writer_.Write(disturbance_);
  }
  bool Acknowledged(std::chrono::nanoseconds timeout) {
    return disturbance_writer_.WaitForAcknowledgments(timeout) &&
           (!handshake_setpoint_ || setpoint_writer_.WaitForAcknowledgments(timeout));
  }

  // Publishes a new set point and waits until it is acknowledged, so that in lockstep the
  // peer holds it before the next measurement reaches it.
  bool WriteSetPoint(double t, const Eigen::VectorXd& r, std::chrono::nanoseconds timeout) {
    setpoint_.sample_time(t);
    neurodmc::dds::ToWire(r, &setpoint_.values());
    return setpoint_writer_.Write(setpoint_) && setpoint_writer_.WaitForAcknowledgments(timeout);
  }

  // One lockstep round trip: Disturbance(k), then Measurement(k), then the control answering
  // k. Returns the round trip in µs, or nullopt on a failed write or a timeout.
  std::optional<double> Exchange(std::uint64_t k, double t, const Eigen::VectorXd& y,
                                 const Eigen::VectorXd& d, std::chrono::nanoseconds timeout,
                                 std::vector<double>* u) {
    disturbance_.sequence_number(k);
    disturbance_.sample_time(t);
    neurodmc::dds::ToWire(d, &disturbance_.values());
    measurement_.sequence_number(k);
    measurement_.sample_time(t);
    neurodmc::dds::ToWire(y, &measurement_.values());
    if (!disturbance_writer_.Write(disturbance_)) return std::nullopt;
    const Clock::time_point start = Clock::now();
    if (!measurement_writer_.Write(measurement_)) return std::nullopt;
    Clock::time_point arrival;
    if (!mailbox_.WaitFor(k, timeout, &arrival, u)) return std::nullopt;
    return std::chrono::duration<double, std::micro>(arrival - start).count();
  }

  const std::string& name() const { return name_; }
  int domain() const { return participant_.domain_id(); }

 private:
  static neurodmc::dds::ReaderOptions<neurodmc::ControlAction> ControlOptions(
      const std::string& loop_id, ControlMailbox* mailbox) {
    neurodmc::dds::ReaderOptions<neurodmc::ControlAction> options;
    options.on_sample = [loop_id, mailbox](const neurodmc::ControlAction& action, const auto&) {
      const Clock::time_point arrival = Clock::now();  // first, before any other work
      if (action.loop_id() == loop_id) mailbox->Put(action, arrival);
    };
    return options;
  }

  std::string name_;
  ControlMailbox mailbox_;
  neurodmc::dds::Participant participant_;
  // The reader first: the peer should know it before it answers (a VOLATILE answer written
  // before the peer's writer matched it would be lost).
  neurodmc::dds::TypedReader<neurodmc::ControlAction> control_reader_;
  neurodmc::dds::TypedWriter<neurodmc::Measurement> measurement_writer_;
  neurodmc::dds::TypedWriter<neurodmc::Disturbance> disturbance_writer_;
  neurodmc::dds::TypedWriter<neurodmc::SetPoint> setpoint_writer_;
  neurodmc::Measurement measurement_;
  neurodmc::Disturbance disturbance_;
  neurodmc::SetPoint setpoint_;
  bool handshake_setpoint_ = false;
  std::mutex status_mutex_;
  std::uint64_t statuses_ = 0;     // guarded by status_mutex_
  std::vector<double> compute_us_;  // guarded by status_mutex_
  std::optional<neurodmc::dds::TypedReader<neurodmc::ControllerStatus>> status_reader_;
};

nlohmann::json Summary(std::vector<double> rtt) {
  std::sort(rtt.begin(), rtt.end());
  const auto percentile = [&](double p) {
    // Nearest rank: the smallest value with at least p of the samples at or below it.
    const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(rtt.size())));
    return rtt[std::clamp<std::size_t>(rank, 1, rtt.size()) - 1];
  };
  double sum = 0.0;
  for (double v : rtt) sum += v;
  const auto round = [](double v) { return std::round(v * 100.0) / 100.0; };
  return {{"p50", round(percentile(0.50))},
          {"p90", round(percentile(0.90))},
          {"p99", round(percentile(0.99))},
          {"mean", round(sum / static_cast<double>(rtt.size()))},
          {"min", round(rtt.front())},
          {"max", round(rtt.back())}};
}

int Run(const Options& options) {
  // Everything that can be wrong with the configuration fails here, before any process.
  const neurodmc::config::PlantScenario scenario = neurodmc::config::LoadPlantScenario(options.config);
  auto plant = neurodmc::config::MakePlant(scenario.plant);
  neurodmc::plant::RunSchedule schedule(scenario, neurodmc::plant::PatternKind::kTraining);

  const int domain = options.domain >= 0 ? options.domain : 10 + 2 * static_cast<int>(getpid() % 100);
  const int loop_domain = domain, echo_domain = domain + 1;
  if (echo_domain > neurodmc::dds::kMaxDomainId) {
    throw std::runtime_error("--domain must leave room for the echo's domain (at most " +
                             std::to_string(neurodmc::dds::kMaxDomainId - 1) + ")");
  }
  const std::string loop_id = "bench-" + std::to_string(getpid());
  const std::string bin = SelfDirectory();
  const std::string controller_path =
      options.controller.empty() ? bin + "/neurodmc-controller" : options.controller;
  const std::string echo_path = options.echo.empty() ? bin + "/neurodmc-bench-echo" : options.echo;

  TempFile udp_qos;
  std::string qos;  // empty: every process finds the shipped file
  if (options.transport == "udp") {
    udp_qos.path = (std::filesystem::temp_directory_path() /
                    ("neurodmc-bench-loop-" + std::to_string(getpid()) + "-qos.xml"))
                       .string();
    qos = MakeUdpQosFile(udp_qos.path);
  }
  std::vector<std::string> controller_argv = {
      controller_path, "--domain", std::to_string(loop_domain), "--loop-id", loop_id,
      "--config", options.config, "--log-level", options.child_log_level};
  std::vector<std::string> echo_argv = {echo_path, "--domain", std::to_string(echo_domain),
                                        "--loop-id", loop_id, "--log-level",
                                        options.child_log_level};
  if (!qos.empty()) {
    for (auto* argv : {&controller_argv, &echo_argv}) {
      argv->push_back("--qos");
      argv->push_back(qos);
    }
  }
  if (options.echo_status) echo_argv.push_back("--status");
  for (const std::string& a : options.controller_args) controller_argv.push_back(a);

  // --pin: this process (its main thread now, and so every thread Fast DDS starts later) on
  // the first allowed CPU, both peers on the second: the placement is the same for both, so
  // neither series is luckier with the scheduler than the other.
  int plant_cpu = -1, peer_cpu = -1;
  if (options.pin) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    std::vector<int> ids;
    if (sched_getaffinity(0, sizeof allowed, &allowed) == 0) {
      for (int i = 0; i < CPU_SETSIZE; ++i) {
        if (CPU_ISSET(i, &allowed)) ids.push_back(i);
      }
    }
    if (ids.size() >= 2) {
      plant_cpu = ids[0];
      peer_cpu = ids[1];
      cpu_set_t mine;
      CPU_ZERO(&mine);
      CPU_SET(plant_cpu, &mine);
      if (sched_setaffinity(0, sizeof mine, &mine) != 0) {
        throw std::runtime_error(std::string("cannot pin to a CPU: ") + std::strerror(errno));
      }
      spdlog::info("pinned: this process on CPU {}, the peers on CPU {}", plant_cpu, peer_cpu);
    } else {
      spdlog::info("fewer than 2 CPUs allowed: not pinned");
    }
  }

  // The peers start while this process makes its participants. Those are deleted before
  // the children are ended (declared after them), on every path: a peer then has no reader
  // left whose acknowledgment it would wait for on its way out.
  ChildProcess controller("neurodmc-controller", controller_argv, peer_cpu);
  ChildProcess echo("neurodmc-bench-echo", echo_argv, peer_cpu);
  std::optional<PlantEnd> loop_end, echo_end;
  loop_end.emplace("loop", loop_domain, qos, loop_id, options.status_reader);
  echo_end.emplace("echo", echo_domain, qos, loop_id, options.status_reader && options.echo_status);

  spdlog::info("waiting for the controller (domain {}) and the echo (domain {})", loop_domain,
               echo_domain);
  const Clock::time_point discovery_deadline = Clock::now() + Seconds(options.discovery_timeout);
  const auto matched = [&] { return loop_end->Matched(true) && echo_end->Matched(false); };
  while (!matched()) {
    if (!controller.Running() || !echo.Running()) {
      spdlog::error("a peer ended during discovery: controller {}, echo {}", controller.how(),
                    echo.how());
      return kExitFailure;
    }
    if (Clock::now() > discovery_deadline || neurodmc::process::ShutdownSignal::requested()) {
      spdlog::error("discovery incomplete after {} s (controller matched: {}, echo matched: {})",
                    options.discovery_timeout, loop_end->Matched(true), echo_end->Matched(false));
      return kExitTimeout;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  const double sample_time = plant->sample_time();
  Eigen::VectorXd last_setpoint = schedule.Cycle(0).setpoint.row(0).transpose();
  Eigen::VectorXd last_disturbance = schedule.Cycle(0).disturbance.row(0).transpose();
  {
    const Eigen::VectorXd& d0 = last_disturbance;
    if (!loop_end->StartHandshake(0, d0, &last_setpoint) || !echo_end->StartHandshake(0, d0, nullptr)) {
      spdlog::error("the first writes failed");
      return kExitFailure;
    }
    bool loop_ready = false, echo_ready = false;
    while (!(loop_ready && echo_ready)) {
      loop_ready = loop_ready || loop_end->Acknowledged(std::chrono::milliseconds(20));
      echo_ready = echo_ready || echo_end->Acknowledged(std::chrono::milliseconds(20));
      if (Clock::now() > discovery_deadline || neurodmc::process::ShutdownSignal::requested() ||
          !controller.Running() || !echo.Running()) {
        spdlog::error("the peers did not acknowledge within {} s (controller: {}, {}; echo: {}, {})",
                      options.discovery_timeout, loop_ready, controller.how(), echo_ready,
                      echo.how());
        return kExitTimeout;
      }
    }
  }
  spdlog::info("both peers matched and acknowledged");

  const auto timeout = Seconds(options.timeout);
  std::vector<double> loop_rtt, echo_rtt, u;
  loop_rtt.reserve(static_cast<std::size_t>(options.samples));
  echo_rtt.reserve(static_cast<std::size_t>(options.samples));
  std::uint64_t loop_k = 0, echo_k = 0;

  // One closed-loop sample of the real plant against the controller.
  const auto loop_sample = [&](bool record) -> bool {
    if (neurodmc::process::ShutdownSignal::requested()) return false;
    const int cycle = static_cast<int>(loop_k / schedule.cycle_samples());
    const neurodmc::plant::SignalSchedule& now = schedule.Cycle(cycle);
    const int row = static_cast<int>(loop_k % schedule.cycle_samples());
    const Eigen::VectorXd r = now.setpoint.row(row).transpose();
    const Eigen::VectorXd d = now.disturbance.row(row).transpose();
    const double t = static_cast<double>(loop_k) * sample_time;
    if (r != last_setpoint) {  // in lockstep the controller must hold it before y(k) comes
      if (!loop_end->WriteSetPoint(t, r, timeout)) {
        spdlog::error("the set point at sample {} was not acknowledged", loop_k);
        return false;
      }
      last_setpoint = r;
    }
    const std::optional<double> rtt = loop_end->Exchange(loop_k, t, plant->output(), d, timeout, &u);
    if (!rtt) {
      if (!neurodmc::process::ShutdownSignal::requested()) {
        spdlog::error("no control answered loop sample {} within {} s (controller: {})", loop_k,
                      options.timeout, controller.Running() ? "running" : controller.how());
      }
      return false;
    }
    if (u.size() != static_cast<std::size_t>(plant->num_inputs())) {
      spdlog::error("the controller answered sample {} with {} MVs, not {}", loop_k, u.size(),
                    plant->num_inputs());
      return false;
    }
    const Eigen::Map<const Eigen::VectorXd> mv(u.data(), static_cast<Eigen::Index>(u.size()));
    if (plant->Advance(mv, d) != neurodmc::plant::AdvanceStatus::kOk) {
      spdlog::error("the plant could not advance at sample {}", loop_k);
      return false;
    }
    last_disturbance = d;
    if (*rtt > 10000.0) spdlog::debug("loop sample {}: {:.0f} us", loop_k, *rtt);
    if (record) loop_rtt.push_back(*rtt);
    ++loop_k;
    return true;
  };
  // One bare ping-pong with the echo: messages of the same sizes (the loop's latest values).
  const auto echo_sample = [&](bool record) -> bool {
    if (neurodmc::process::ShutdownSignal::requested()) return false;
    const double t = static_cast<double>(echo_k) * sample_time;
    const std::optional<double> rtt =
        echo_end->Exchange(echo_k, t, plant->output(), last_disturbance, timeout, &u);
    if (!rtt) {
      if (!neurodmc::process::ShutdownSignal::requested()) {
        spdlog::error("no echo answered sample {} within {} s (echo: {})", echo_k, options.timeout,
                      echo.Running() ? "running" : echo.how());
      }
      return false;
    }
    if (*rtt > 10000.0) spdlog::debug("echo sample {}: {:.0f} us", echo_k, *rtt);
    if (record) echo_rtt.push_back(*rtt);
    ++echo_k;
    return true;
  };

  const auto failed = [] {
    if (neurodmc::process::ShutdownSignal::requested()) spdlog::warn("interrupted: stopping the peers");
    return kExitFailure;
  };
  spdlog::info("warm-up: {} samples each", options.warmup);
  for (long i = 0; i < options.warmup; ++i) {
    if (!echo_sample(false) || !loop_sample(false)) return failed();
  }
  spdlog::info("measuring {} samples each, alternating in blocks of {}", options.samples,
               options.block);
  const Clock::time_point started = Clock::now();
  const ProcessUsage controller_before = ReadUsage(controller.pid());
  const ProcessUsage echo_before = ReadUsage(echo.pid());
  long next_report = options.samples / 10;
  while (static_cast<long>(loop_rtt.size()) < options.samples) {
    const long block = std::min<long>(options.block, options.samples - static_cast<long>(loop_rtt.size()));
    for (long i = 0; i < block; ++i) {
      if (!echo_sample(true)) return failed();
    }
    for (long i = 0; i < block; ++i) {
      if (!loop_sample(true)) return failed();
    }
    if (static_cast<long>(loop_rtt.size()) >= next_report) {
      spdlog::info("{}/{} samples", loop_rtt.size(), options.samples);
      next_report += std::max(1L, options.samples / 10);
    }
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
  // What each peer spent per timed sample (both readers' callbacks, the writes, and whatever
  // else its threads did meanwhile: Fast DDS's timers and its own idle loop).
  const auto per_sample = [&](const ProcessUsage& before, const ProcessUsage& after) {
    const double n = static_cast<double>(options.samples);
    return nlohmann::json{
        {"cpu_us_per_sample", std::round((after.cpu_us - before.cpu_us) / n * 100.0) / 100.0},
        {"context_switches_per_sample",
         std::round((after.context_switches - before.context_switches) / n * 100.0) / 100.0}};
  };
  const nlohmann::json peer_usage = {
      {"controller", per_sample(controller_before, ReadUsage(controller.pid()))},
      {"echo", per_sample(echo_before, ReadUsage(echo.pid()))}};

  // With a status reader: a ControllerStatus must have come for every sample.
  nlohmann::json statuses;
  std::vector<double> compute_us;
  if (loop_end->has_status_reader()) {
    std::vector<double> ignored;
    const std::uint64_t loop_statuses =
        loop_end->WaitForStatuses(loop_k, std::chrono::seconds(5), &compute_us);
    statuses["loop"] = {{"received", loop_statuses}, {"expected", loop_k}};
    if (echo_end->has_status_reader()) {
      const std::uint64_t echo_statuses =
          echo_end->WaitForStatuses(echo_k, std::chrono::seconds(5), &ignored);
      statuses["echo"] = {{"received", echo_statuses}, {"expected", echo_k}};
    }
    if (loop_statuses != loop_k) {
      spdlog::error("{} ControllerStatus samples for {} samples", loop_statuses, loop_k);
      return kExitFailure;
    }
  }
  loop_end.reset();
  echo_end.reset();
  const std::string controller_end = controller.Stop(std::chrono::seconds(5));
  const std::string echo_end_how = echo.Stop(std::chrono::seconds(5));
  if (!controller.exited_ok() || !echo.exited_ok()) {
    spdlog::error("a peer did not exit cleanly: controller {}, echo {}", controller_end,
                  echo_end_how);
    return kExitFailure;
  }

  nlohmann::json out;
  out["loop_rtt_us"] = Summary(loop_rtt);
  out["raw_rtt_us"] = Summary(echo_rtt);
  const auto round3 = [](double v) { return std::round(v * 1000.0) / 1000.0; };
  out["ratio_p50"] = round3(out["loop_rtt_us"]["p50"].get<double>() /
                            out["raw_rtt_us"]["p50"].get<double>());
  out["ratio_p99"] = round3(out["loop_rtt_us"]["p99"].get<double>() /
                            out["raw_rtt_us"]["p99"].get<double>());
  out["samples"] = options.samples;
  out["warmup"] = options.warmup;
  out["block"] = options.block;
  out["transport"] = options.transport == "udp" ? "UDPv4 loopback" : "default (SHM + UDPv4)";
  out["echo_publishes_status"] = options.echo_status;
  out["status_reader"] = options.status_reader;
  if (!statuses.is_null()) out["statuses"] = statuses;
  if (!compute_us.empty()) out["controller_compute_us"] = Summary(compute_us);
  out["pinned"] = plant_cpu >= 0 ? nlohmann::json{{"plant_cpu", plant_cpu}, {"peers_cpu", peer_cpu}}
                                 : nlohmann::json(false);
  out["scenario"] = options.config;
  if (!options.controller_args.empty()) out["controller_args"] = options.controller_args;
  out["domains"] = {{"loop", loop_domain}, {"echo", echo_domain}};
  out["elapsed_s"] = std::round(elapsed * 100.0) / 100.0;
  out["peer_usage"] = peer_usage;
  std::cout << out.dump(2) << std::endl;
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"neurodmc-bench-loop: the closed-loop round trip over DDS (this process plays the "
               "plant; neurodmc-controller answers), against a bare DDS ping-pong of the same "
               "messages and QoS (neurodmc-bench-echo). Prints JSON on stdout."};
  Options options;
  app.add_option("--samples", options.samples, "timed samples of each kind")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--warmup", options.warmup, "untimed samples of each kind first")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--block", options.block, "samples per block; the two kinds alternate by block")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--config", options.config, "the scenario the controller and the plant run")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--domain", options.domain,
                 "the controller's domain id; the echo uses the next one (default: from the PID)")
      ->check(CLI::Range(0, neurodmc::dds::kMaxDomainId - 1));
  app.add_option("--transport", options.transport,
                 "default (shared memory between local processes) or udp (UDPv4 loopback only)")
      ->check(CLI::IsMember({"default", "udp"}))
      ->capture_default_str();
  app.add_flag("--echo-status", options.echo_status,
               "the echo also publishes a ControllerStatus per sample, as the controller does");
  app.add_flag("--status-reader", options.status_reader,
               "subscribe to the peers' ControllerStatus too, as a monitor would (the echo's only "
               "with --echo-status), and check that every sample got one");
  app.add_flag("--pin,!--no-pin", options.pin,
               "pin this process to one CPU and both peers to another, so that both get the same "
               "placement (default: on, when 2 CPUs are allowed)");
  app.add_option("--timeout", options.timeout, "seconds to wait for one answer")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--discovery-timeout", options.discovery_timeout,
                 "seconds to wait for both peers to match")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--controller", options.controller,
                 "the controller binary (default: neurodmc-controller next to this one)");
  app.add_option("--controller-arg", options.controller_args,
                 "an extra argument for the controller, e.g. --controller-arg=--checkpoint=w.txt "
                 "(repeatable)")
      ->allow_extra_args(false);
  app.add_option("--echo", options.echo,
                 "the echo binary (default: neurodmc-bench-echo next to this one)");
  app.add_option("--log-level", options.log_level, "this process's log level")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  app.add_option("--child-log-level", options.child_log_level, "the peers' log level")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  return neurodmc::process::RunProcess("neurodmc-bench-loop", [&] {
    neurodmc::process::SetUpLogging("bench-loop", options.log_level);
    neurodmc::process::ShutdownSignal::Install();
    return Run(options);
  });
}
