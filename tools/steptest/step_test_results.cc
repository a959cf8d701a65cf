#include "tools/steptest/step_test_results.h"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "controller/step_response_identification.h"
#include "controller/step_response_model.h"
#include "tools/metrics/atomic_file.h"

namespace neurodmc::steptest {

StepTestFiles ResolveFiles(const std::string& out, const std::string& report,
                           const std::string& record, const std::string& plot, bool no_plot) {
  const std::string suffix = ".csv";
  const std::string stem = out.size() > suffix.size() && out.compare(out.size() - suffix.size(),
                                                                     suffix.size(), suffix) == 0
                               ? out.substr(0, out.size() - suffix.size())
                               : out;
  StepTestFiles files;
  files.model_csv = out;
  files.report_json = report.empty() ? stem + ".json" : report;
  files.record_csv = record.empty() ? stem + "_record.csv" : record;
  if (!no_plot) files.plot_png = plot.empty() ? stem + ".png" : plot;
  return files;
}

nlohmann::json WriteStepTestResults(const StepTestRecorder& recorder, StepTestSummary summary,
                                    const StepTestFiles& files) {
  summary.model_csv = files.model_csv;
  long late = 0;
  const controller::StepTestRecord record = recorder.Record(&late);
  if (late > 0) {
    spdlog::warn(
        "{} controls came after the plant had advanced: the record holds the MVs it "
        "really applied",
        late);
  }
  summary.late_controls = late;
  // The raw samples first: they stay even if the fit refuses them.
  WriteRecordCsv(record, summary, files.record_csv);
  spdlog::info("{} samples recorded in {:.2f} s ({})", summary.samples, summary.wall_seconds,
               files.record_csv);

  const controller::IdentificationResult result = [&] {
    try {
      return controller::IdentifyStepResponse(record, summary.identification);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
  }();
  controller::WriteStepResponseCsv(result.model, files.model_csv);
  const nlohmann::json report = ReportJson(summary, result);
  metrics::WriteTextFile(files.report_json, report.dump(2) + "\n");
  for (const auto& element : report["elements"]) {
    spdlog::info("{} / {}: gain {:.6g} (largest standard error {:.2g})",
                 element["output"].get<std::string>(), element["column"].get<std::string>(),
                 element["gain"].get<double>(), element["max_standard_error"].get<double>());
  }
  for (std::size_t i = 0; i < summary.disturbances.size(); ++i) {
    const bool moved = result.disturbance_regressed[i];
    if (moved && !summary.identification.identify_disturbances) {
      spdlog::info(
          "{} moved: fitted to keep it out of the MV columns, written as zero (add "
          "--identify-disturbance to write it)",
          summary.disturbances[i]);
    } else if (!moved) {
      spdlog::info("{} held during the test: its columns are zero", summary.disturbances[i]);
    }
  }
  if (!files.plot_png.empty()) {
    PlotStepResponses(summary, summary.identification.identify_disturbances, files.model_csv,
                      files.plot_png);
  }
  spdlog::info("model written to {} (residual RMS {}, report {})", files.model_csv,
               report["fit"]["residual_rms"].dump(), files.report_json);
  return report;
}

}  // namespace neurodmc::steptest
