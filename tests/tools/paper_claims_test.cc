// The paper's claims (NOTES.md, "What the paper claims"), each with a margin, on the
// shipped default scenarios. They run the same code as `neurodmc-experiment`.
#include <gtest/gtest.h>

#include <cstdio>
#include <numeric>
#include <string>

#include "tools/experiment/experiments.h"

namespace neurodmc::experiment {
namespace {

const std::string kScenarios = std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/";

double Total(const nlohmann::json& ise) {
  double total = 0.0;
  for (double v : ise) total += v;
  return total;
}

class PaperClaimsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    wood_berry_ = new config::Scenario(config::LoadScenario(kScenarios + "wood_berry.yaml"));
    williams_otto_ = new config::Scenario(config::LoadScenario(kScenarios + "williams_otto.yaml"));
  }
  static void TearDownTestSuite() {
    delete wood_berry_;
    delete williams_otto_;
  }
  static ExperimentContext Context(const config::Scenario* scenario, const std::string& name) {
    ExperimentContext context;
    context.scenario = scenario;
    context.folder = ::testing::TempDir() + "claims/" + name;
    context.plots = false;
    return context;
  }
  static config::Scenario* wood_berry_;
  static config::Scenario* williams_otto_;
};
config::Scenario* PaperClaimsTest::wood_berry_ = nullptr;
config::Scenario* PaperClaimsTest::williams_otto_ = nullptr;

// Claims 1-2 (Figs. 5-7): the ISE falls sharply and ΔU_d mostly vanishes.
TEST_F(PaperClaimsTest, TrainingCutsIseAndDisturbanceMoves) {
  const nlohmann::json s = RunTraining(Context(wood_berry_, "wb_train")).summary;
  const auto& cycles = s["ise_per_cycle"];
  ASSERT_EQ(cycles.size(), static_cast<std::size_t>(wood_berry_->training.cycles));
  const double last = Total(cycles.back());
  // Sharply, within a few cycles: by the third the ISE is below 0.3 × DMC alone (the
  // normalised update does most of it within the first), and it stays there.
  EXPECT_LE(Total(cycles[2]), 0.3 * Total(s["dmc_alone_ise"]));
  EXPECT_LE(last, 0.3 * Total(s["dmc_alone_ise"]));
  EXPECT_LE(last, Total(cycles[0]));
  // ΔU_d against the DMC alone's on the same pattern: the normalised update learns much of
  // the feedforward within the first cycle, so cycle 1 is no longer "before learning".
  for (std::size_t j = 0; j < s["dud_rms_dmc_alone"].size(); ++j) {
    EXPECT_LE(s["dud_rms_last_cycle"][j].get<double>(),
              0.3 * s["dud_rms_dmc_alone"][j].get<double>())
        << "MV " << j;
    EXPECT_LT(s["dud_rms_last_cycle"][j].get<double>(), s["dud_rms_first_cycle"][j].get<double>())
        << "MV " << j;
  }
}

// Claim 3 (Figs. 8a-b): the advantage holds on a pattern drawn from another seed.
TEST_F(PaperClaimsTest, TrainedNetworkGeneralizes) {
  const nlohmann::json s = RunGeneralization(Context(wood_berry_, "wb_generalize")).summary;
  EXPECT_LE(Total(s["nn_ise"]), 0.3 * Total(s["dmc_alone_ise"]));
}

// Claim 4 (Fig. 8c): with half of the weights zeroed it still beats DMC alone on average.
TEST_F(PaperClaimsTest, DamagedNetworkStillHelps) {
  const nlohmann::json s = RunFault(Context(wood_berry_, "wb_fault")).summary;
  double mean = 0.0;
  for (const auto& ise : s["damaged_nn_ise"]) mean += Total(ise);
  mean /= static_cast<double>(s["damaged_nn_ise"].size());
  EXPECT_LT(mean, Total(s["dmc_alone_ise"]));
  EXPECT_EQ(s["damaged_weights"].get<int>(), 30);  // half of 4·10 + 10·2
}

// Claim 5 (Figs. 8d-f): under mismatch, NN < feedforward DMC < DMC alone.
TEST_F(PaperClaimsTest, NetworkBeatsFeedforwardUnderMismatch) {
  const nlohmann::json s = RunMismatch(Context(wood_berry_, "wb_mismatch")).summary;
  EXPECT_LT(Total(s["nn_ise"]), Total(s["ffdmc_ise"]));
  EXPECT_LT(Total(s["ffdmc_ise"]), Total(s["dmc_alone_ise"]));
}

// Claim 6 (Fig. 9): learning from random set-point and disturbance steps.
TEST_F(PaperClaimsTest, LearnsFromRandomPatterns) {
  const nlohmann::json s = RunRandom(Context(wood_berry_, "wb_random")).summary;
  const auto& ratio = s["ratio_per_cycle"];
  const std::size_t n = ratio.size();
  ASSERT_GE(n, 6u);
  const double first =
      (ratio[0].get<double>() + ratio[1].get<double>() + ratio[2].get<double>()) / 3;
  const double last =
      (ratio[n - 1].get<double>() + ratio[n - 2].get<double>() + ratio[n - 3].get<double>()) / 3;
  EXPECT_LE(last, 0.7 * first);
  EXPECT_LT(last, 1.0);
}

// Claim 7 (Fig. 10): on the nonlinear reactor, NN < feedforward DMC and NN < DMC alone.
TEST_F(PaperClaimsTest, WilliamsOttoNetworkBeatsBothDmcs) {
  const nlohmann::json s = RunWilliamsOtto(Context(williams_otto_, "wo")).summary;
  EXPECT_LT(Total(s["nn_ise"]), Total(s["ffdmc_ise"]));
  EXPECT_LT(Total(s["nn_ise"]), Total(s["dmc_alone_ise"]));
}

// Claim 7 at the paper's range (F_b within ±5 kg/s), which needs F_a ≥ 0 (the limits of
// williams_otto_paper_range.yaml): the run goes to the end, F_a never below 0, and learning
// still beats DMC alone, as feedforward DMC does. The network does not beat feedforward
// DMC there (measured: ISE 1.03e-3 against 0.85e-3): most of the ISE is made while F_a is
// pinned at 0 and no controller can hold the CVs (controller/LIMITS.md); the closing note of
// issue 10 says so.
TEST_F(PaperClaimsTest, WilliamsOttoAtThePapersRangeKeepsTheFeedNonNegative) {
  const config::Scenario scenario =
      config::LoadScenario(kScenarios + "williams_otto_paper_range.yaml");
  ExperimentContext context = Context(&scenario, "wo_paper_range");
  context.name = "wo_paper_range";
  const nlohmann::json s = RunWilliamsOtto(context).summary;
  EXPECT_GE(s["lowest_inputs"][0].get<double>(), 0.0);
  EXPECT_LT(s["lowest_inputs"][0].get<double>(), 1e-6) << "F_a never reached its limit";
  EXPECT_LT(Total(s["nn_ise"]), Total(s["dmc_alone_ise"]));
  EXPECT_LT(Total(s["ffdmc_ise"]), Total(s["dmc_alone_ise"]));
  std::printf("±5 kg/s: ISE DMC %.4g, feedforward DMC %.4g, DMC + NN %.4g\n",
              Total(s["dmc_alone_ise"]), Total(s["ffdmc_ise"]), Total(s["nn_ise"]));
}

// A fixed seed gives a bit-identical run; another weight seed gives another run.
TEST_F(PaperClaimsTest, FixedSeedGivesBitIdenticalRuns) {
  config::Scenario short_run = *wood_berry_;
  short_run.training.cycles = 3;
  const nlohmann::json a = RunTraining(Context(&short_run, "seed_a")).summary;
  const nlohmann::json b = RunTraining(Context(&short_run, "seed_b")).summary;
  EXPECT_EQ(a.dump(), b.dump());  // dump() prints every double exactly
  short_run.learner.seed += 1;
  const nlohmann::json c = RunTraining(Context(&short_run, "seed_c")).summary;
  EXPECT_NE(a["ise_per_cycle"].dump(), c["ise_per_cycle"].dump());
}

}  // namespace
}  // namespace neurodmc::experiment
