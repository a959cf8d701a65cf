#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tools/monitor/loop_view.h"

namespace neurodmc::monitor {

struct ExportOptions {
  std::string out_dir;
  /// Only this loop, with its files directly in out_dir. Empty: as recorded (the one loop,
  /// or with --all-loops every loop, each in out_dir/<loop id>/).
  std::string loop_id;
  /// Overrides the recorded cycle length when > 0.
  int cycle_samples = 0;
  bool plots = true;
  /// The run to export (log_runs.h); 0: the last one.
  int run = 0;
  /// A DMC-alone run's summary.json (an export of a `--kind dmc` loop on the same scenario
  /// and pattern): its ISE per cycle is drawn on ise_per_cycle.png as the reference. Empty:
  /// no reference line.
  std::string dmc_alone_summary;
};

/// What was written for one loop.
struct LoopExport {
  std::string loop_id;
  std::string folder;
  std::string trace_csv;           ///< the joined time series
  std::string ise_csv;             ///< ISE per complete cycle
  std::string summary_json;        ///< this loop's summary
  std::vector<std::string> plots;  ///< the PNGs that were drawn
  std::vector<CycleResult> cycles;
  nlohmann::ordered_json summary;
};

struct ExportResult {
  std::vector<LoopExport> loops;
  std::string summary_json;  ///< out_dir/summary.json
};

/// Replays a sample log (in arrival order, through the same LoopView as the live monitor,
/// so the ISE per cycle is the same bit for bit) and writes, per loop:
///   trace.csv          seq, time, y:*, r:*, d:*, u:*, u_dmc:*, u_network:*, delta_u_model:*,
///                      delta_u_disturbance:*, d_hat:*, accepted, in_ise; one row per joined
///                      sample in sequence order; numbers exact (shortest round-trip text), an
///                      empty field where a topic did not arrive
///   ise_per_cycle.csv  cycle, first_seq, ise:* (per CV), total
///   ise_dmc_alone.csv  cycle, ise:* of the DMC-alone reference (with dmc_alone_summary only)
///   cvs.png            a panel per CV (y and r), then a panel per disturbance
///   mvs.png            per MV a panel of the absolute U, then one of its deviations U_c, U_n
///   ise_per_cycle.png  a panel per CV, with the DMC-alone line when given
///                      (the PNGs by gnuplot, skipped with a warning if it fails; every axis
///                      carries the plant file's unit when the log recorded it)
///   summary.json       {"loop_id", "domain", "samples" (LoopCounters::samples),
///                      "measurements" (all, repeats included), "rejected",
///                      "late", "held", "overridden", "constrained", "qp_failures",
///                      "guarded", "rollbacks" (the controller's counters, summed over its
///                      restarts), "learning_warnings" ({name: joined samples with that
///                      learning warning in force}, one entry per warning), "output_at_bound_mvs"
///                      (the MVs marked at their bound), "network_output_scale",
///                      "network_input_scale" (the learner's scales, from the last status;
///                      empty without a network),
///                      "not_accepted", "invalid_measurements", "stale", "joined", "in_ise",
///                      "cycle_samples", "sample_time", "time_unit", "outputs", "cycles" (the
///                      1-based numbers of the complete cycles), "ise_per_cycle" ([per CV] for
///                      each of them), "ise_total_per_cycle", "finished" (the run was closed
///                      cleanly), "run" (its id), "runs" (how many the log holds), "db",
///                      "trace_csv", "ise_csv", "dmc_alone_summary" (the reference's path, or
///                      empty)}
/// and out_dir/summary.json: the loop's summary, or {"loops": [...]} with several loops.
/// @throws std::runtime_error when the log cannot be read, a file cannot be written, or the
///         DMC-alone summary cannot be read or has another number of CVs.
ExportResult ExportSampleLog(const std::string& db_path, const ExportOptions& options);

/// A loop id as a file name: characters other than [A-Za-z0-9._-] become '_'.
std::string SafeFileName(const std::string& loop_id);

}  // namespace neurodmc::monitor
