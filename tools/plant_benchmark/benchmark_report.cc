#include "tools/plant_benchmark/benchmark_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "tools/metrics/atomic_file.h"
#include "tools/metrics/csv_file.h"
#include "tools/metrics/figure.h"

namespace neurodmc::plant_benchmark {

namespace {

using nlohmann::json;

std::string Format(const char* format, double value) {
  char text[48];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text)
    quoted += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return quoted + "\"";
}

std::string Size(const PlantResult& p) {
  return std::to_string(p.size) + "×" + std::to_string(p.size);
}

std::string LearnerMode(const LearnerSection& learner) {
  std::string mode = learner.hand_scales ? "hand scales" : "defaults (learner: {})";
  if (!learner.extra_yaml.empty()) mode += " + " + learner.extra_yaml;
  return mode;
}

std::string PlotLearnerMode(const LearnerSection& learner) {
  std::string mode = learner.hand_scales ? "hand scales" : "defaults";
  if (!learner.extra_yaml.empty()) mode += " + " + learner.extra_yaml;
  return mode;
}

// gnuplot's enhanced text reads {} _ ^ @ & ~ as markup.
std::string PlotText(const std::string& text) {
  std::string plain;
  for (char c : text) {
    if (std::string("{}_^@&~").find(c) == std::string::npos) plain += c;
  }
  return plain;
}

// A log axis that shows every ratio and the line at 1 with room: decades around them.
std::pair<double, double> LogRange(const std::vector<double>& a, const std::vector<double>& b) {
  double lo = 1.0, hi = 1.0;
  for (const std::vector<double>* values : {&a, &b}) {
    for (double v : *values) {
      if (v > 0.0 && std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  return {std::pow(10.0, std::floor(std::log10(lo))),
          std::pow(10.0, std::floor(std::log10(hi)) + 1)};
}

void WriteResultsCsv(const BenchmarkRun& run, const BenchmarkGoal& goal, const std::string& path) {
  std::ostringstream out;
  out.precision(10);
  out << "plant,seed,size,disturbances,cond,model_horizon,prediction_horizon,move_suppression,"
         "step_samples,dmc_ise,ff_ise,nn_ise,ff_ratio,nn_ratio,dmc_training_ise,"
         "first_training_ise,last_training_ise,worse_training_cycles,learning_paused,"
         "uncontrolled_training_ise,rejected_draws,pass,error\n";
  for (const PlantResult& p : run.plants) {
    const BenchmarkSettings& s = p.settings;
    out << p.index << "," << p.seed << "," << p.size << "," << p.num_disturbances << ","
        << p.condition << "," << s.model_horizon << "," << s.prediction_horizon << ","
        << s.move_suppression << "," << s.step_samples << ",";
    if (p.ok()) {
      out << p.dmc_ise << "," << p.ff_ise << "," << p.nn_ise << "," << p.ff_ratio << ","
          << p.nn_ratio << "," << p.dmc_training_ise << ","
          << (p.training_ise.empty() ? 0.0 : p.training_ise.front()) << ","
          << (p.training_ise.empty() ? 0.0 : p.training_ise.back()) << ","
          << p.worse_training_cycles << "," << (p.learning_paused ? 1 : 0) << ","
          << p.uncontrolled_training_ise << "," << p.rejected.size() << ","
          << (p.passes(goal) ? 1 : 0) << ",\n";
    } else {
      out << ",,,,,,,,,,," << p.rejected.size() << ",0," << CsvField(p.error) << "\n";
    }
  }
  metrics::WriteTextFile(path, out.str());
}

void WriteTable(const BenchmarkRun& run, const ReportContext& c, const std::string& path) {
  const BenchmarkGoal& goal = c.options->goal;
  const BenchmarkSummary& s = run.summary;
  std::ostringstream out;
  out << "# neurodmc-plant-benchmark: " << s.plants << " random plants, seed " << c.options->seed
      << "\n\nThe network after " << c.options->cycles
      << " training cycles (learning on, on the training pattern), tested with learning off on "
         "an unseen pattern; DMC alone and feedforward DMC on the same pattern. Learner: "
      << LearnerMode(c.options->learner) << ".\n\n"
      << "**" << Verdict(s, goal) << "**\n\n"
      << "- NN/DMC ≤ " << goal.ratio << ": " << Format("%.0f", 100.0 * s.fraction_reaching_ratio)
      << " % of the plants (goal ≥ " << Format("%.0f", 100.0 * goal.fraction) << " %)\n"
      << "- NN/DMC > 1 (worse than DMC alone): " << s.worse_than_dmc << " (goal 0)\n"
      << "- median NN/DMC " << Format("%.3f", s.median_nn_ratio) << ", worst "
      << Format("%.3f", s.worst_nn_ratio) << "; median FF/DMC " << Format("%.3f", s.median_ff_ratio)
      << "\n"
      << "- plants with a training cycle above DMC alone: " << s.plants_worse_in_training
      << "\n- plants that failed to run: " << s.failed << "\n\n"
      << "![distribution](distribution.png)\n\n"
      << "| plant | size | nd | cond | DMC ISE | FF/DMC | NN/DMC | pass |\n"
      << "|---:|:---:|---:|---:|---:|---:|---:|:---|\n";
  for (const PlantResult& p : run.plants) {
    out << "| " << p.index << " | " << Size(p) << " | " << p.num_disturbances << " | "
        << Format("%.1f", p.condition) << " | ";
    if (p.ok()) {
      out << Format("%.4g", p.dmc_ise) << " | " << Format("%.3f", p.ff_ratio) << " | "
          << Format("%.3f", p.nn_ratio) << " | " << (p.passes(goal) ? "yes" : "**no**");
      if (p.worse_training_cycles > 0) {
        out << " (" << p.worse_training_cycles << " training cycles above DMC)";
      }
      out << " |\n";
    } else {
      std::string reason = p.error;
      std::replace(reason.begin(), reason.end(), '|', '/');
      std::replace(reason.begin(), reason.end(), '\n', ' ');
      out << " | | | **failed**: " << reason << " |\n";
    }
  }
  bool any_rejected = false;
  for (const PlantResult& p : run.plants) {
    for (const RejectedDraw& r : p.rejected) {
      if (!any_rejected) out << "\nDrawn again (DMC alone did not control the draw):\n\n";
      any_rejected = true;
      out << "- plant " << p.index << ", draw " << r.draw << ": seed " << r.seed << ", cond "
          << Format("%.1f", r.condition) << ", DMC alone / uncontrolled ISE "
          << Format("%.3g", r.dmc_over_uncontrolled) << "\n";
    }
  }
  metrics::WriteTextFile(path, out.str());
}

json PlantJson(const PlantResult& p, const BenchmarkGoal& goal) {
  json j;
  j["plant"] = p.index;
  j["seed"] = p.seed;
  j["size"] = p.size;
  j["disturbances"] = p.num_disturbances;
  j["cond"] = p.condition;
  j["settings"] = {{"model_horizon", p.settings.model_horizon},
                   {"prediction_horizon", p.settings.prediction_horizon},
                   {"control_horizon", p.settings.control_horizon},
                   {"move_suppression", p.settings.move_suppression},
                   {"step_samples", p.settings.step_samples},
                   {"training_seed", p.settings.training_seed},
                   {"generalization_seed", p.settings.generalization_seed}};
  j["rejected_draws"] = json::array();
  for (const RejectedDraw& r : p.rejected) {
    j["rejected_draws"].push_back({{"draw", r.draw},
                                   {"seed", r.seed},
                                   {"cond", r.condition},
                                   {"dmc_over_uncontrolled", r.dmc_over_uncontrolled}});
  }
  if (!p.ok()) {
    j["error"] = p.error;
    return j;
  }
  j["dmc_ise"] = p.dmc_ise;
  j["ff_ise"] = p.ff_ise;
  j["nn_ise"] = p.nn_ise;
  j["ff_ratio"] = p.ff_ratio;
  j["nn_ratio"] = p.nn_ratio;
  j["dmc_training_ise"] = p.dmc_training_ise;
  j["dmc_first_training_ise"] = p.dmc_first_training_ise;
  j["uncontrolled_training_ise"] = p.uncontrolled_training_ise;
  j["training_ise"] = p.training_ise;
  j["worse_training_cycles"] = p.worse_training_cycles;
  j["learning_paused"] = p.learning_paused;
  j["pass"] = p.passes(goal);
  return j;
}

void WriteSummary(const BenchmarkRun& run, const ReportContext& c, const std::string& path) {
  const BenchmarkOptions& o = *c.options;
  const BenchmarkSummary& s = run.summary;
  json summary;
  summary["generator"] = "neurodmc-plant-benchmark";
  summary["command_line"] = c.command_line;
  summary["seed"] = o.seed;
  summary["cycles"] = o.cycles;
  summary["learner"] = LearnerMode(o.learner);
  summary["goal"] = {{"ratio", o.goal.ratio}, {"fraction", o.goal.fraction}};
  summary["plants"] = s.plants;
  summary["failed"] = s.failed;
  summary["fraction_reaching_ratio"] = s.fraction_reaching_ratio;
  summary["worse_than_dmc"] = s.worse_than_dmc;
  summary["worst_nn_ratio"] = s.worst_nn_ratio;
  summary["median_nn_ratio"] = s.median_nn_ratio;
  summary["median_ff_ratio"] = s.median_ff_ratio;
  summary["plants_worse_in_training"] = s.plants_worse_in_training;
  summary["rejected_draws"] = s.rejected_draws;
  summary["max_dmc_over_uncontrolled"] = o.max_dmc_over_uncontrolled;
  summary["goal_met"] = s.goal_met;
  summary["verdict"] = Verdict(s, o.goal);
  summary["seconds"] = run.seconds;
  summary["results"] = json::array();
  for (const PlantResult& p : run.plants) summary["results"].push_back(PlantJson(p, o.goal));
  metrics::WriteTextFile(path, summary.dump(2) + "\n");
}

// Sorted ratios (each its own order) against the fraction of plants at or below them.
bool WriteDistribution(const BenchmarkRun& run, const ReportContext& c, const std::string& out) {
  std::vector<double> nn, ff;
  for (const PlantResult& p : run.plants) {
    if (!p.ok()) continue;
    nn.push_back(p.nn_ratio);
    ff.push_back(p.ff_ratio);
  }
  if (nn.empty()) return false;
  std::sort(nn.begin(), nn.end());
  std::sort(ff.begin(), ff.end());
  const int n = static_cast<int>(nn.size());
  Eigen::MatrixXd rows(n, 5);
  for (int i = 0; i < n; ++i) {
    rows.row(i) << 100.0 * (i + 1) / n, nn[static_cast<std::size_t>(i)],
        ff[static_cast<std::size_t>(i)], c.options->goal.ratio, 1.0;
  }
  metrics::WriteTableCsv({"percent_of_plants", "nn_over_dmc", "ff_over_dmc", "goal", "dmc_alone"},
                         rows, out + "/distribution.csv");
  const std::string title =
      PlotText("ISE on the unseen pattern / DMC alone's, " + std::to_string(n) +
               " random plants, each curve sorted; learner " + PlotLearnerMode(c.options->learner));
  const std::string csv = "distribution.csv";
  const auto [y_min, y_max] = LogRange(nn, ff);
  char goal[64];
  std::snprintf(goal, sizeof goal, "goal: %g (for %g %% of the plants)", c.options->goal.ratio,
                100.0 * c.options->goal.fraction);
  metrics::Figure figure{
      "distribution.png",
      title,
      "% of the plants at or below the ratio",
      {{"ISE / ISE of DMC alone",
        true,
        {{csv, 1, 2, "DMC + NN after " + std::to_string(c.options->cycles) + " cycles"},
         {csv, 1, 3, "feedforward DMC (exact model)"},
         {csv, 1, 4, goal},
         {csv, 1, 5, "DMC alone: 1"}},
        y_min,
        y_max}}};
  return c.plots && metrics::RenderFigure(figure, out);
}

// Per training cycle, the spread over the plants of training ISE / DMC alone's.
bool WriteLearningCurve(const BenchmarkRun& run, const ReportContext& c, const std::string& out) {
  std::vector<const PlantResult*> ran;
  std::size_t cycles = 0;
  for (const PlantResult& p : run.plants) {
    if (p.ok() && !p.training_ise.empty()) {
      ran.push_back(&p);
      cycles = std::max(cycles, p.training_ise.size());
    }
  }
  if (ran.empty()) return false;
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(cycles), 6);
  for (std::size_t k = 0; k < cycles; ++k) {
    std::vector<double> ratios;
    for (const PlantResult* p : ran) {
      if (k < p->training_ise.size()) ratios.push_back(p->training_ise[k] / p->dmc_training_ise);
    }
    std::sort(ratios.begin(), ratios.end());
    auto quantile = [&](double q) {
      return ratios[static_cast<std::size_t>(
          std::lround(q * static_cast<double>(ratios.size() - 1)))];
    };
    rows.row(static_cast<Eigen::Index>(k)) << static_cast<double>(k + 1), ratios.front(),
        quantile(0.5), quantile(0.9), ratios.back(), 1.0;
  }
  metrics::WriteTableCsv({"cycle", "best", "median", "p90", "worst", "dmc_alone"}, rows,
                         out + "/learning_curve.csv");
  const std::string csv = "learning_curve.csv";
  std::vector<double> all(static_cast<std::size_t>(rows.rows()) * 4);
  for (Eigen::Index k = 0; k < rows.rows(); ++k) {
    for (int j = 0; j < 4; ++j) all[static_cast<std::size_t>(4 * k + j)] = rows(k, 1 + j);
  }
  const auto [y_min, y_max] = LogRange(all, {});
  metrics::Figure figure{
      "learning_curve.png",
      PlotText("Training: ISE per cycle / DMC alone's on the training pattern, over " +
               std::to_string(ran.size()) + " plants; learner " +
               PlotLearnerMode(c.options->learner)),
      "training cycle",
      {{"ISE / ISE of DMC alone",
        true,
        {{csv, 1, 2, "best plant"},
         {csv, 1, 3, "median"},
         {csv, 1, 4, "90th percentile"},
         {csv, 1, 5, "worst plant"},
         {csv, 1, 6, "DMC alone: 1"}},
        y_min,
        y_max}}};
  return c.plots && metrics::RenderFigure(figure, out);
}

}  // namespace

void WriteReport(const BenchmarkRun& run, const ReportContext& c, const std::string& out) {
  WriteResultsCsv(run, c.options->goal, out + "/results.csv");
  WriteTable(run, c, out + "/table.md");
  WriteSummary(run, c, out + "/summary.json");
  WriteDistribution(run, c, out);
  WriteLearningCurve(run, c, out);
}

std::string Verdict(const BenchmarkSummary& s, const BenchmarkGoal& goal) {
  std::ostringstream out;
  out << (s.goal_met ? "goal met: " : "goal missed: ")
      << Format("%.0f", 100.0 * s.fraction_reaching_ratio) << " % of " << s.plants
      << " plants reach NN/DMC ≤ " << goal.ratio << " (goal "
      << Format("%.0f", 100.0 * goal.fraction) << " %), " << s.worse_than_dmc
      << " worse than DMC alone, worst " << Format("%.3f", s.worst_nn_ratio) << ", median "
      << Format("%.3f", s.median_nn_ratio);
  if (s.failed > 0) out << ", " << s.failed << " failed to run";
  return out.str();
}

}  // namespace neurodmc::plant_benchmark
