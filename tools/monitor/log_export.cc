#include "tools/monitor/log_export.h"

#include <cmath>
#include <filesystem>
#include <iterator>
#include <map>
#include <sstream>

#include "tools/metrics/atomic_file.h"
#include "tools/metrics/axis_label.h"
#include "tools/metrics/figure.h"
#include "tools/monitor/dmc_alone_reference.h"
#include "tools/monitor/log_reader.h"
#include "tools/monitor/log_replay.h"
#include "tools/monitor/vector_text.h"

namespace neurodmc::monitor {

namespace {

using Json = nlohmann::ordered_json;

// Names for n signals: the recorded ones when they fit, else prefix1..prefixn.
std::vector<std::string> NamesOr(const std::vector<std::string>& names, int n,
                                 const std::string& prefix) {
  if (static_cast<int>(names.size()) == n) return names;
  std::vector<std::string> generic;
  for (int i = 0; i < n; ++i) generic.push_back(prefix + std::to_string(i + 1));
  return generic;
}

// n fields of v, or n empty fields when v has not n values; a non-finite value (a bad
// reading) is an empty field too.
void AppendFields(std::string& line, const Eigen::VectorXd& v, int n) {
  for (int i = 0; i < n; ++i) {
    line += ',';
    if (v.size() == n && std::isfinite(v(i))) line += FormatExact(v(i));
  }
}

// Column numbers (1-based, as gnuplot counts) of trace.csv.
struct Columns {
  int ny, nu, nd;
  int time() const { return 2; }
  int y(int i) const { return 3 + i; }
  int r(int i) const { return 3 + ny + i; }
  int d(int i) const { return 3 + 2 * ny + i; }
  int u(int i) const { return 3 + 2 * ny + nd + i; }
  int u_dmc(int i) const { return u(0) + nu + i; }
  int u_network(int i) const { return u(0) + 2 * nu + i; }
  // After u_network: ΔU_m, ΔU_d (nu each), d̂ (ny), accepted, in_ise, then the CV states.
  int cv_state(int i) const { return u(0) + 5 * nu + ny + 2 + i; }
};

std::string TraceCsv(const std::vector<JoinedSample>& samples, const std::vector<std::string>& y,
                     const std::vector<std::string>& u, const std::vector<std::string>& d) {
  const int ny = static_cast<int>(y.size());
  const int nu = static_cast<int>(u.size());
  const int nd = static_cast<int>(d.size());
  std::string text = "seq,time";
  auto add = [&](const std::string& prefix, const std::vector<std::string>& names) {
    for (const std::string& name : names) text += "," + prefix + ":" + name;
  };
  add("y", y);
  add("r", y);
  add("d", d);
  add("u", u);
  add("u_dmc", u);
  add("u_network", u);
  add("delta_u_model", u);
  add("delta_u_disturbance", u);
  add("d_hat", y);
  text += ",accepted,in_ise";
  add("cv_state", y);
  text += "\n";
  for (const JoinedSample& s : samples) {
    std::string line = std::to_string(s.sequence_number) + "," + FormatExact(s.sample_time);
    AppendFields(line, s.y, ny);
    AppendFields(line, s.r, ny);
    AppendFields(line, s.d, nd);
    AppendFields(line, s.u, nu);
    AppendFields(line, s.u_dmc, nu);
    AppendFields(line, s.u_network, nu);
    AppendFields(line, s.delta_u_model, nu);
    AppendFields(line, s.delta_u_disturbance, nu);
    AppendFields(line, s.disturbance_estimate, ny);
    line += s.has_status ? (s.accepted ? ",1" : ",0") : ",";
    line += s.in_ise ? ",1" : ",0";
    AppendFields(line, s.cv_state, ny);
    text += line + "\n";
  }
  return text;
}

std::string IseCsv(const std::vector<CycleResult>& cycles, const std::vector<std::string>& y) {
  std::string text = "cycle,first_seq";
  for (const std::string& name : y) text += ",ise:" + name;
  text += ",total\n";
  for (const CycleResult& c : cycles) {
    text += std::to_string(c.cycle) + "," + std::to_string(c.first_sequence);
    for (Eigen::Index i = 0; i < c.stats.ise.size(); ++i) text += "," + FormatExact(c.stats.ise(i));
    text += "," + FormatExact(c.stats.Total()) + "\n";
  }
  return text;
}

Json ToJson(const Eigen::VectorXd& v) {
  Json array = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) array.push_back(v(i));
  return array;
}

std::string ReferenceCsv(const std::vector<ReferenceCycle>& cycles,
                         const std::vector<std::string>& y) {
  std::string text = "cycle";
  for (const std::string& name : y) text += ",ise:" + name;
  text += "\n";
  for (const ReferenceCycle& c : cycles) {
    text += std::to_string(c.cycle);
    for (Eigen::Index i = 0; i < c.ise.size(); ++i) text += "," + FormatExact(c.ise(i));
    text += "\n";
  }
  return text;
}

// What the plots show, besides the samples.
struct PlotInputs {
  std::string loop_id;
  std::vector<std::string> y, u, d;
  metrics::SignalNames units;
  std::string time_unit;
  bool have_samples = false;
  bool had_bad_cvs = false;
  std::vector<CycleResult> cycles;
  bool have_reference = false;  ///< ise_dmc_alone.csv was written
  bool reference_positive = true;
};

std::vector<std::string> DrawPlots(const std::string& folder, const PlotInputs& in) {
  using metrics::IseUnit;
  using metrics::UnitOf;
  using metrics::WithUnit;
  std::vector<std::string> drawn;
  const auto& y = in.y;
  const auto& u = in.u;
  const Columns col{static_cast<int>(y.size()), static_cast<int>(u.size()),
                    static_cast<int>(in.d.size())};
  const std::string xlabel = WithUnit("time", in.time_unit);
  auto draw = [&](const metrics::Figure& figure) {
    if (metrics::RenderFigure(figure, folder)) drawn.push_back(folder + "/" + figure.png);
  };
  auto at = [](const std::vector<std::string>& names, int i) -> const std::string& {
    return names[static_cast<std::size_t>(i)];
  };
  if (in.have_samples) {
    metrics::Figure cvs{
        "cvs.png", in.loop_id + ": CVs against set points, disturbances under them", xlabel, {}};
    for (int i = 0; i < col.ny; ++i) {
      cvs.panels.push_back({WithUnit(at(y, i), UnitOf(in.units.outputs, i)),
                            false,
                            {{"trace.csv", col.time(), col.y(i), "y"},
                             {"trace.csv", col.time(), col.r(i), "set point r"}}});
    }
    if (in.had_bad_cvs) {
      // When a CV went bad: each CV's state under the trends (BAD_VALUES.md).
      metrics::Panel states{"CV state: 0 GOOD, 1 PRED, 2 DROP, 3 SHED", false, {}, -0.2, 3.2};
      for (int i = 0; i < col.ny; ++i) {
        states.series.push_back({"trace.csv", col.time(), col.cv_state(i), "state " + at(y, i)});
      }
      cvs.panels.push_back(states);
    }
    // The disturbances the CVs answer, on the same time axis.
    for (int i = 0; i < col.nd; ++i) {
      cvs.panels.push_back({WithUnit(at(in.d, i), UnitOf(in.units.disturbances, i)),
                            false,
                            {{"trace.csv", col.time(), col.d(i), "disturbance d"}}});
    }
    draw(cvs);
    // The absolute U (the operating point's MVs and more) and its deviations U_c and U_n
    // (about 0) on panels of their own: on one axis the deviations would be flat lines.
    metrics::Figure mvs{"mvs.png", in.loop_id + ": MVs, U = U_{op} + U_c + U_n", xlabel, {}};
    for (int i = 0; i < col.nu; ++i) {
      const std::string unit = UnitOf(in.units.inputs, i);
      mvs.panels.push_back(
          {WithUnit(at(u, i), unit), false, {{"trace.csv", col.time(), col.u(i), "U"}}});
      mvs.panels.push_back({WithUnit(at(u, i) + " deviation", unit),
                            false,
                            {{"trace.csv", col.time(), col.u_dmc(i), "U_c (DMC)"},
                             {"trace.csv", col.time(), col.u_network(i), "U_n (network)"}}});
    }
    draw(mvs);
  }
  if (!in.cycles.empty()) {
    bool positive = in.reference_positive;
    for (const CycleResult& c : in.cycles) positive = positive && (c.stats.ise.array() > 0.0).all();
    metrics::Figure ise{"ise_per_cycle.png", in.loop_id + ": ISE per cycle", "cycle", {}};
    for (int i = 0; i < col.ny; ++i) {
      metrics::Panel panel{
          WithUnit("ISE " + at(y, i), IseUnit(UnitOf(in.units.outputs, i), in.time_unit)),
          positive,
          {{"ise_per_cycle.csv", 1, 3 + i, "this run"}}};
      if (in.have_reference) panel.series.push_back({"ise_dmc_alone.csv", 1, 2 + i, "DMC alone"});
      ise.panels.push_back(panel);
    }
    draw(ise);
  }
  return drawn;
}

LoopExport ExportLoop(const std::string& db_path, const SampleLogContents& contents,
                      const LoopShape& shape, const std::string& loop_id, const std::string& folder,
                      const ExportOptions& options) {
  const ReplayedLoop replay = ReplayLoop(contents, shape, loop_id);
  const std::vector<JoinedSample>& joined = replay.joined;

  const LogMeta& meta = contents.meta;
  const auto y = NamesOr(meta.names.outputs, shape.num_outputs, "y");
  const auto u = NamesOr(meta.names.inputs, shape.num_inputs, "u");
  const auto d = NamesOr(meta.names.disturbances, shape.num_disturbances, "d");

  std::filesystem::create_directories(folder);
  LoopExport out;
  out.loop_id = loop_id;
  out.folder = folder;
  out.trace_csv = folder + "/trace.csv";
  out.ise_csv = folder + "/ise_per_cycle.csv";
  out.summary_json = folder + "/summary.json";
  out.cycles = replay.cycles;
  metrics::WriteTextFile(out.trace_csv, TraceCsv(joined, y, u, d));
  metrics::WriteTextFile(out.ise_csv, IseCsv(out.cycles, y));
  PlotInputs plot{loop_id, y, u, d, meta.units, meta.time_unit, !joined.empty(), false, out.cycles};
  if (!options.dmc_alone_summary.empty()) {
    const std::vector<ReferenceCycle> reference =
        ReadDmcAloneReference(options.dmc_alone_summary, loop_id, shape.num_outputs);
    metrics::WriteTextFile(folder + "/ise_dmc_alone.csv", ReferenceCsv(reference, y));
    plot.have_reference = !reference.empty();
    for (const ReferenceCycle& c : reference) {
      plot.reference_positive = plot.reference_positive && (c.ise.array() > 0.0).all();
    }
  }
  if (options.plots) {
    for (const JoinedSample& s : joined)
      plot.had_bad_cvs = plot.had_bad_cvs || (s.cv_state.array() != 0.0).any();
    out.plots = DrawPlots(folder, plot);
  }

  const LoopCounters& n = replay.counters;
  Json cycle_numbers = Json::array(), ise = Json::array(), totals = Json::array();
  for (const CycleResult& c : out.cycles) {
    cycle_numbers.push_back(c.cycle);
    ise.push_back(ToJson(c.stats.ise));
    totals.push_back(c.stats.Total());
  }
  Json& s = out.summary;
  s["loop_id"] = loop_id;
  s["domain"] = meta.domain;
  s["samples"] = n.samples;
  s["measurements"] = n.measurements;
  s["rejected"] = n.rejected;
  s["late"] = n.late;
  s["held"] = n.held;
  s["overridden"] = n.overridden;
  s["constrained"] = n.constrained;
  s["qp_failures"] = n.qp_failures;
  s["guarded"] = n.guarded;
  s["rollbacks"] = n.rollbacks;
  // The learning watch: joined samples per warning in force, the MVs found at their bound,
  // and the learner's scales as the last status gave them.
  Json warnings = Json::object();
  for (std::size_t i = 0; i < std::size(dds::kLearningWarningNames); ++i) {
    warnings[dds::kLearningWarningNames[i].name] = n.warning_samples[i];
  }
  s["learning_warnings"] = warnings;
  Json at_bound = Json::array();
  for (std::size_t j = 0; j < n.output_at_bound_mvs.size(); ++j) {
    if (n.output_at_bound_mvs[j]) {
      at_bound.push_back(j < u.size() ? u[j] : "u" + std::to_string(j + 1));
    }
  }
  s["output_at_bound_mvs"] = at_bound;
  s["network_output_scale"] = ToJson(replay.latest.network_output_scale);
  s["network_input_scale"] = ToJson(replay.latest.network_input_scale);
  s["not_accepted"] = n.not_accepted;
  s["invalid_measurements"] = n.invalid_measurements;
  s["stale"] = n.stale;
  s["joined"] = n.joined;
  s["in_ise"] = n.in_ise;
  s["cycle_samples"] = shape.cycle_samples;
  s["sample_time"] = shape.sample_time;
  s["time_unit"] = meta.time_unit;
  s["outputs"] = y;
  s["cycles"] = cycle_numbers;
  s["ise_per_cycle"] = ise;
  s["ise_total_per_cycle"] = totals;
  s["finished"] = !contents.run.finished_at.empty();
  s["run"] = contents.run.id;
  s["runs"] = contents.runs.size();
  s["db"] = db_path;
  s["trace_csv"] = out.trace_csv;
  s["ise_csv"] = out.ise_csv;
  s["dmc_alone_summary"] = options.dmc_alone_summary;
  metrics::WriteTextFile(out.summary_json, s.dump(2) + "\n");
  return out;
}

}  // namespace

std::string SafeFileName(const std::string& loop_id) {
  std::string name = loop_id.empty() ? std::string("_") : loop_id;
  for (char& c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) c = '_';
  }
  if (name == "." || name == "..") name = "_";
  return name;
}

ExportResult ExportSampleLog(const std::string& db_path, const ExportOptions& options) {
  const bool one_loop = !options.loop_id.empty();
  SampleLogContents contents = ReadSampleLog(db_path, options.loop_id, options.run);
  LoopShape shape = contents.meta.shape;
  if (options.cycle_samples > 0) shape.cycle_samples = options.cycle_samples;
  std::filesystem::create_directories(options.out_dir);

  ExportResult result;
  result.summary_json = options.out_dir + "/summary.json";
  if (one_loop || !contents.meta.all_loops) {
    const std::string loop_id = one_loop ? options.loop_id : contents.meta.loop_id;
    LoopExport loop = ExportLoop(db_path, contents, shape, loop_id, options.out_dir, options);
    result.loops.push_back(std::move(loop));
    return result;  // its summary is out_dir/summary.json already
  }
  Json all;
  all["db"] = db_path;
  all["loops"] = Json::array();
  for (const std::string& loop_id : contents.LoopIds()) {
    LoopExport loop = ExportLoop(db_path, contents, shape, loop_id,
                                 options.out_dir + "/" + SafeFileName(loop_id), options);
    all["loops"].push_back(loop.summary);
    result.loops.push_back(std::move(loop));
  }
  metrics::WriteTextFile(result.summary_json, all.dump(2) + "\n");
  return result;
}

}  // namespace neurodmc::monitor
