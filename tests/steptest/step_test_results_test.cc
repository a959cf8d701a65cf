#include "tools/steptest/step_test_results.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "controller/step_response_model.h"
#include "tests/support/log_capture.h"
#include "tests/support/test_folder.h"

namespace neurodmc::steptest {
namespace {

namespace fs = std::filesystem;
using neurodmc::testing::LogCapture;

TEST(StepTestResultsTest, TheOtherFilesSitNextToTheModel) {
  const StepTestFiles files = ResolveFiles("out/wb.csv", "", "", "", false);
  EXPECT_EQ(files.model_csv, "out/wb.csv");
  EXPECT_EQ(files.report_json, "out/wb.json");
  EXPECT_EQ(files.record_csv, "out/wb_record.csv");
  EXPECT_EQ(files.plot_png, "out/wb.png");
  EXPECT_EQ(ResolveFiles("model", "", "", "", false).report_json, "model.json");
  EXPECT_EQ(ResolveFiles(".csv", "", "", "", false).report_json, ".csv.json");
  const StepTestFiles given = ResolveFiles("m.csv", "r.json", "rec.csv", "p.png", false);
  EXPECT_EQ(given.report_json, "r.json");
  EXPECT_EQ(given.record_csv, "rec.csv");
  EXPECT_EQ(given.plot_png, "p.png");
  EXPECT_EQ(ResolveFiles("m.csv", "", "", "p.png", true).plot_png, "");
}

// One MV, one CV, no disturbance: y(k) = 5 + 2 (u(k − 1) − base), so every step-response
// coefficient is 2.
struct PureGain {
  PureGain() {
    controller::StepTestSettings settings;
    settings.base = Eigen::VectorXd::Constant(1, 1.0);
    settings.step = Eigen::VectorXd::Constant(1, 0.5);
    settings.hold = 6;
    settings.repeats = 2;
    settings.settle = 3;
    plan.emplace(settings);
    summary.plant = "gain";
    summary.time_unit = "s";
    summary.loop_id = "a";
    summary.outputs = {"y"};
    summary.inputs = {"u"};
    summary.plan = settings;
    summary.identification.horizon = 3;
    summary.samples = plan->total_samples();
  }
  // Runs the whole plan through @p recorder.
  void Run(StepTestRecorder& recorder) const {
    double previous_u = 1.0;
    for (int k = 0; k < plan->total_samples(); ++k) {
      const auto answer =
          recorder.OnMeasurement(static_cast<std::uint64_t>(k),
                                 Eigen::VectorXd::Constant(1, 5.0 + 2.0 * (previous_u - 1.0)));
      ASSERT_TRUE(answer);
      previous_u = answer->u(0);
    }
  }
  std::optional<controller::StepTestPlan> plan;
  StepTestSummary summary;
};

TEST(StepTestResultsTest, WritesTheRecordTheModelAndTheReport) {
  PureGain test;
  StepTestRecorder recorder(*test.plan, 1, 0, 1.0);
  test.Run(recorder);
  const std::string folder = neurodmc::testing::TestFolder("step_test_results");
  const StepTestFiles files = ResolveFiles(folder + "/gain.csv", "", "", "", /*no_plot=*/true);
  LogCapture log;
  const nlohmann::json report = WriteStepTestResults(recorder, test.summary, files);
  EXPECT_TRUE(fs::exists(files.record_csv));
  EXPECT_TRUE(fs::exists(files.report_json));
  EXPECT_FALSE(fs::exists(folder + "/gain.png"));
  const controller::StepResponseModel model = controller::ReadStepResponseCsv(files.model_csv);
  ASSERT_EQ(model.horizon, 3);
  for (int i = 1; i <= 3; ++i) EXPECT_NEAR(model.input_step(i)(0, 0), 2.0, 1e-9) << i;
  EXPECT_EQ(report["model_csv"], files.model_csv);
  EXPECT_EQ(report["late_controls"], 0);
  EXPECT_EQ(report["samples"], test.plan->total_samples());
  ASSERT_EQ(report["elements"].size(), 1u);
  EXPECT_NEAR(report["elements"][0]["gain"].get<double>(), 2.0, 1e-9);
  EXPECT_TRUE(log.Contains("[info] y / u: gain 2 (largest standard error")) << log.text();
  EXPECT_TRUE(log.Contains("[info] model written to " + files.model_csv)) << log.text();
}

TEST(StepTestResultsTest, AnIncompleteRecordIsRefused) {
  PureGain test;
  StepTestRecorder recorder(*test.plan, 1, 0, 1.0);
  ASSERT_TRUE(recorder.OnMeasurement(0, Eigen::VectorXd::Constant(1, 5.0)));
  EXPECT_THROW(
      WriteStepTestResults(recorder, test.summary,
                           ResolveFiles(::testing::TempDir() + "never.csv", "", "", "", true)),
      std::logic_error);
}

}  // namespace
}  // namespace neurodmc::steptest
