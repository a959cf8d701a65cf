// neurodmc-bench-loop: the closed-loop round trip over DDS, against a bare DDS ping-pong.
//
//   this process (the plant)                              child processes
//   PlantRunner (lockstep): Plant::Advance(u, d) → y ─→ Writer<Disturbance>(k) ─┐
//                                  Writer<Measurement>(k)  ─┼─→ neurodmc-controller (domain A)
//   ControlMailbox ← Reader<ControlAction>(k) ←──────────────┘    Dmc + Mlp, learning online
//
//   PlantRunner (lockstep): the loop's messages ─→ Writer<Disturbance>, Writer<Measurement>
//   ControlMailbox ← Reader<ControlAction>(k) ←─────────────── neurodmc-bench-echo (domain B)
//
// One round trip is timed from just before Measurement(k) is first written to the moment the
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
// to another (--no-pin: the scheduler decides). The loop is a real lockstep closed loop:
// the scenario's plant (Wood-Berry: 2 CVs, 2 MVs, 1 disturbance) is advanced with each
// control received, under the scenario's training disturbance pattern, by the PlantRunner
// that neurodmc-plant runs.
//
// stdout: one JSON object; stderr: progress. The children are ended by PID (SIGTERM, a
// bounded wait, then SIGKILL) on every exit path.
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "idl/participant.h"
#include "tools/bench/loop_bench.h"
#include "tools/process/process_support.h"

int main(int argc, char** argv) {
  CLI::App app{
      "neurodmc-bench-loop: the closed-loop round trip over DDS (this process plays the "
      "plant; neurodmc-controller answers), against a bare DDS ping-pong of the same "
      "messages and QoS (neurodmc-bench-echo). Prints JSON on stdout."};
  neurodmc::bench::LoopBenchOptions options;
  options.config = std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/wood_berry.yaml";
  std::string log_level = "info";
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
  app.add_flag("--secure", options.secure,
               "also time a secured loop (DDS Security, a throwaway keystore): a second "
               "controller with an identity, driven in the same blocks, and report its round "
               "trips against the unsecured loop's and both discovery times");
  app.add_option("--protection", options.protection,
                 "with --secure: full (submessages and payloads encrypted) or payload "
                 "(payloads only; see neurodmc-keystore init --help)")
      ->check(CLI::IsMember({"full", "payload"}))
      ->capture_default_str();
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
  app.add_option("--log-level", log_level, "this process's log level")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  app.add_option("--child-log-level", options.child_log_level, "the peers' log level")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  return neurodmc::process::RunProcess("neurodmc-bench-loop", [&] {
    neurodmc::process::SetUpLogging("bench-loop", log_level);
    neurodmc::process::ShutdownSignal::Install();
    nlohmann::json out;
    const int code = neurodmc::bench::LoopBench(options).Run(&out);
    if (code == neurodmc::process::kExitOk) std::cout << out.dump(2) << std::endl;
    return code;
  });
}
