// neurodmc-bench-scale: what one controller process costs as it hosts more loops.
//
//   this process: N simulated Wood-Berry plants ──Measurement/Disturbance (loop i)──┐
//                 Reader<ControlAction> → ControlHold per loop ←─ neurodmc-controller --loop × N
//
// For each size N (default 1, 8, 64) ScaleBench starts one neurodmc-controller serving N
// loops (one DMC + network each, learning online; with --processes P, P controllers on the
// same domain, the loops dealt to them in turn), and every --period seconds of wall clock
// it advances each plant with its latest control and publishes its sample (real time, all
// loops at once, as N plants on one clock would). Measured over --seconds after a warm-up:
// - the controller's CPU idle (every loop matched, no sample yet; --idle-seconds) and busy
//   (each thread's time on a CPU, from /proc/PID/task/*/schedstat: finer than the 10-ms
//   ticks of /proc/PID/stat), as a share of one core, and per loop-sample;
// - its resident memory, idle and busy, and per loop;
// - the round trip per sample: from just before Measurement(k) of loop i is written to the
//   moment the ControlAction answering it reaches this process (p50, p99, max);
// - with --monitor DIR, a neurodmc-monitor recording every loop: its CPU, and the distinct
//   samples its log holds per topic against those published (a recorder that keeps up
//   loses none).
// stdout: one JSON object; stderr: progress. The controller is ended by PID.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "tools/bench/scale_bench.h"
#include "tools/process/process_support.h"

int main(int argc, char** argv) {
  CLI::App app{
      "neurodmc-bench-scale: CPU and round trip of one neurodmc-controller process "
      "hosting 1, 8, 64 loops at a fixed period, against simulated Wood-Berry plants."};
  neurodmc::bench::ScaleBenchOptions options;
  options.scenario = std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/wood_berry.yaml";
  app.add_option("--sizes", options.sizes, "loops per controller process")->capture_default_str();
  app.add_option("--period", options.period, "seconds between samples of every loop")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--seconds", options.seconds, "measured seconds per size")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--warmup", options.warmup, "periods before measuring")->capture_default_str();
  app.add_option("--processes", options.processes,
                 "controller processes the loops are dealt to, on one domain (CPU and memory "
                 "are summed over them)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--idle-seconds", options.idle_seconds,
                 "seconds the idle controller is measured, before any sample")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--scenario", options.scenario, "the loops' scenario")->check(CLI::ExistingFile);
  app.add_option("--monitor", options.monitor_folder,
                 "also run neurodmc-monitor --all-loops, recording to DIR/loops-N.sqlite, and "
                 "count what reached its log");
  app.add_flag("--echo", options.echo,
               "answer the loops with neurodmc-bench-echo --status instead of the controller: "
               "the DDS path alone, nothing computed (the controller_* figures are then the "
               "echo's)");
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  try {
    const neurodmc::bench::ScaleBench bench(options);
    nlohmann::json results = nlohmann::json::array();
    const int domain = 100 + static_cast<int>(getpid() % 120);
    std::cerr << "neurodmc-bench-scale on domain " << domain << ", one sample per loop every "
              << options.period << " s, " << options.seconds << " s measured per size\n";
    for (int size : options.sizes) results.push_back(bench.RunSize(size, domain));
    std::cout << nlohmann::json{{"benchmark", "scale"}, {"results", results}}.dump(2) << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "neurodmc-bench-scale: " << e.what() << "\n";
    return 1;
  }
}
