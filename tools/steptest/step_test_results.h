#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "tools/steptest/step_test_recorder.h"
#include "tools/steptest/step_test_report.h"

namespace neurodmc::steptest {

/// The files a step test writes.
struct StepTestFiles {
  std::string model_csv;    ///< what `model: {source: csv}` loads
  std::string report_json;  ///< the settings and the fit
  std::string record_csv;   ///< the recorded samples
  std::string plot_png;     ///< the step responses; empty for none
};

/// The model CSV is @p out; each other file, unless given, sits next to it with its stem
/// (model.csv → model.json, model_record.csv, model.png).
StepTestFiles ResolveFiles(const std::string& out, const std::string& report,
                           const std::string& record, const std::string& plot, bool no_plot);

/// The end of a complete step test: writes the record (first: it stays even if the fit
/// refuses it), fits the step responses, writes the model CSV, the report and the plot,
/// and logs the gain of every element and what became of each disturbance. Returns the
/// report. @p summary as StepTestSession::Summary gives it.
/// @throws std::runtime_error when the fit refuses the record or a file cannot be written;
///         std::logic_error when @p recorder is not complete.
nlohmann::json WriteStepTestResults(const StepTestRecorder& recorder, StepTestSummary summary,
                                    const StepTestFiles& files);

}  // namespace neurodmc::steptest
