#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "controller/step_response_identification.h"
#include "controller/step_test_plan.h"

namespace neurodmc::steptest {

/// What a step test did and found, for the JSON report next to the model file.
struct StepTestSummary {
  std::string plant;  ///< the plant file's name
  std::string time_unit;
  std::string loop_id;
  int domain = 0;
  std::vector<std::string> outputs, inputs, disturbances;  ///< signal names
  controller::StepTestSettings plan;
  controller::IdentificationSettings identification;
  int samples = 0;
  unsigned long long first_sequence = 0;
  double wall_seconds = 0.0;
  long late_controls = 0;  ///< controls the plant did not have in time (real time only)
  std::string model_csv;   ///< as written
};

/// The settings, the fit (rows, residual RMS, noise σ̂, largest standard error and gain of
/// every element, truncation residual) and which disturbances were regressed or written.
nlohmann::json ReportJson(const StepTestSummary& summary,
                          const controller::IdentificationResult& result);

/// The recorded samples as CSV: k, u…, d…, y… (absolute values).
void WriteRecordCsv(const controller::StepTestRecord& record, const StepTestSummary& summary,
                    const std::string& path);

/// A PNG of the identified step responses (one panel per output, one curve per column),
/// drawn by gnuplot from the model CSV. False, with a warning, when gnuplot is missing.
bool PlotStepResponses(const StepTestSummary& summary, bool with_disturbances,
                       const std::string& model_csv, const std::string& png);

}  // namespace neurodmc::steptest
