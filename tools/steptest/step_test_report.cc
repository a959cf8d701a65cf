#include "tools/steptest/step_test_report.h"

#include <filesystem>

#include "tools/metrics/csv_file.h"
#include "tools/metrics/figure.h"

namespace neurodmc::steptest {

namespace {

using nlohmann::json;

json ToJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

std::string ColumnName(const StepTestSummary& summary, int column) {
  const int nu = static_cast<int>(summary.inputs.size());
  return column < nu ? summary.inputs[static_cast<std::size_t>(column)]
                     : summary.disturbances[static_cast<std::size_t>(column - nu)];
}

}  // namespace

json ReportJson(const StepTestSummary& summary, const controller::IdentificationResult& result) {
  const controller::StepResponseModel& model = result.model;
  const int ny = model.num_outputs();
  const int nu = model.num_inputs();
  const int nd = model.num_disturbances();
  json report;
  report["plant"] = summary.plant;
  report["loop_id"] = summary.loop_id;
  report["domain"] = summary.domain;
  report["model_csv"] = summary.model_csv;
  report["plan"] = {
      {"base", ToJson(summary.plan.base)}, {"step", ToJson(summary.plan.step)},
      {"hold", summary.plan.hold},         {"repeats", summary.plan.repeats},
      {"settle", summary.plan.settle},     {"both_directions", summary.plan.both_directions}};
  report["samples"] = summary.samples;
  report["first_sequence"] = summary.first_sequence;
  report["sample_time"] = model.sample_time;
  report["time_unit"] = summary.time_unit;
  report["horizon"] = model.horizon;
  report["wall_seconds"] = summary.wall_seconds;
  report["late_controls"] = summary.late_controls;
  report["fit"] = {{"rows", result.rows},
                   {"parameters_per_output", result.parameters},
                   {"residual_rms", ToJson(result.residual_rms)},
                   {"noise_sigma", ToJson(result.noise_sigma)},
                   {"smoothing", ToJson(result.smoothing)},
                   {"smoothing_setting", summary.identification.smoothing < 0.0
                                             ? json("auto")
                                             : json(summary.identification.smoothing)},
                   {"rest_output", ToJson(result.rest_output)},
                   {"truncation_residual", model.TruncationResidual()}};
  json disturbances = json::array();
  for (int i = 0; i < nd; ++i) {
    const bool moved = result.disturbance_regressed[static_cast<std::size_t>(i)];
    disturbances.push_back({{"name", summary.disturbances[static_cast<std::size_t>(i)]},
                            {"moved", moved},
                            {"identified", moved && summary.identification.identify_disturbances}});
  }
  report["disturbances"] = disturbances;
  // Per element: the gain S_N and the largest standard error over its coefficients.
  json elements = json::array();
  for (int o = 0; o < ny; ++o) {
    for (int c = 0; c < nu + nd; ++c) {
      const bool input = c < nu;
      const double gain = input ? model.input_step(model.horizon)(o, c)
                                : model.disturbance_step(model.horizon)(o, c - nu);
      double largest = 0.0;
      for (int i = 1; i <= model.horizon; ++i) {
        largest = std::max(largest, result.standard_error((i - 1) * ny + o, c));
      }
      elements.push_back({{"output", summary.outputs[static_cast<std::size_t>(o)]},
                          {"column", ColumnName(summary, c)},
                          {"gain", gain},
                          {"max_standard_error", largest}});
    }
  }
  report["elements"] = elements;
  return report;
}

void WriteRecordCsv(const controller::StepTestRecord& record, const StepTestSummary& summary,
                    const std::string& path) {
  std::vector<std::string> header{"k"};
  for (const auto& name : summary.inputs) header.push_back("u:" + name);
  for (const auto& name : summary.disturbances) header.push_back("d:" + name);
  for (const auto& name : summary.outputs) header.push_back("y:" + name);
  const auto samples = record.outputs.rows();
  Eigen::MatrixXd rows(samples, static_cast<Eigen::Index>(header.size()));
  rows << Eigen::VectorXd::LinSpaced(samples, 0.0, static_cast<double>(samples - 1)), record.inputs,
      record.disturbances, record.outputs;
  metrics::WriteTableCsv(header, rows, path);
}

bool PlotStepResponses(const StepTestSummary& summary, bool with_disturbances,
                       const std::string& model_csv, const std::string& png) {
  const std::filesystem::path png_path(png);
  const std::string folder =
      png_path.has_parent_path() ? png_path.parent_path().string() : std::string(".");
  // gnuplot runs in the PNG's folder: name the CSV from there.
  const std::string csv = std::filesystem::relative(std::filesystem::absolute(model_csv),
                                                    std::filesystem::absolute(folder))
                              .string();
  const int nu = static_cast<int>(summary.inputs.size());
  const int nd = static_cast<int>(summary.disturbances.size());
  metrics::Figure figure{png_path.filename().string(),
                         "Identified step responses (" + summary.plant + ")",
                         "time (" + summary.time_unit + ")",
                         {}};
  for (std::size_t o = 0; o < summary.outputs.size(); ++o) {
    metrics::Panel panel{summary.outputs[o] + " per unit step", false, {}};
    for (int c = 0; c < nu + (with_disturbances ? nd : 0); ++c) {
      // The model CSV is output-major: time, then y_o:u1.., y_o:d1.. for each output o.
      panel.series.push_back(
          {csv, 1, 2 + static_cast<int>(o) * (nu + nd) + c, ColumnName(summary, c)});
    }
    figure.panels.push_back(panel);
  }
  return metrics::RenderFigure(figure, folder);
}

}  // namespace neurodmc::steptest
