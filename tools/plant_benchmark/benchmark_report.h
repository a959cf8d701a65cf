#pragma once

#include <string>

#include "tools/plant_benchmark/plant_benchmark.h"

namespace neurodmc::plant_benchmark {

/// What the report says about how the run was made (summary.json's settings).
struct ReportContext {
  const BenchmarkOptions* options = nullptr;
  std::string command_line;
  bool plots = true;
};

/// Writes DIR/results.csv (one row per plant), DIR/table.md, DIR/summary.json,
/// DIR/distribution.csv and DIR/learning_curve.csv, and with plots their figures
/// DIR/distribution.png (the sorted NN/DMC and FF/DMC ratios, log axis, with the goal's
/// lines) and DIR/learning_curve.png. A missing gnuplot leaves a warning and the CSVs.
void WriteReport(const BenchmarkRun& run, const ReportContext& context, const std::string& out);

/// One line: the goal met or missed, with the fraction, the worst ratio and the failures.
std::string Verdict(const BenchmarkSummary& summary, const BenchmarkGoal& goal);

}  // namespace neurodmc::plant_benchmark
