// The learning supervisor in the loop (learner/SUPERVISOR.md), in-process with the experiment
// machinery on the shipped Wood-Berry scenario and its training pattern (Fig. 4a): at η = 1,
// where learning alone diverges, it rolls back and keeps every cycle near DMC alone; at the
// scenario's own η it never fires.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "learner/learning_watch.h"
#include "plant/signal_pattern.h"
#include "tools/config/scenario.h"
#include "tools/experiment/closed_loop.h"

namespace neurodmc::experiment {
namespace {

using config::ControllerKind;

const std::string kWoodBerry =
    std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/wood_berry.yaml";

plant::SignalSchedule TrainingPattern(const config::Scenario& s) {
  return plant::MakeTrainingPattern({s.SamplesIn(s.training.cycle_duration), s.training.steps,
                                     s.training.disturbance_amplitude, s.training.seed},
                                    s.plant.num_outputs());
}

ClosedLoop MakeLoop(const config::Scenario& s, ControllerKind kind) {
  return ClosedLoop(config::MakePlant(s.plant), config::BuildController(s, BuildModel(s), kind));
}

// DMC alone in the periodic regime: the second pass of the pattern (as the experiments do).
double DmcAloneIse(const config::Scenario& s, const plant::SignalSchedule& pattern) {
  ClosedLoop dmc = MakeLoop(s, ControllerKind::kDmc);
  dmc.RunCycle(pattern, false);
  return dmc.RunCycle(pattern, false).Total();
}

struct TrainingRun {
  std::vector<double> ise;  // total over the CVs, per cycle
  int triggers = 0;
  learner::SupervisorCriterion reason = learner::SupervisorCriterion::kNone;
  bool paused = false;
  // The largest statistic of the supervisor over its bound, at the ends of the cycles
  // (windows here: the window is the cycle).
  double weight_ratio = 0.0, training_ratio = 0.0, tracking_ratio = 0.0;
  int windows = 0;
};

double WeightRms(const learner::Mlp& network) {
  double sum = 0.0;
  int count = 0;
  for (const Eigen::MatrixXd& w : network.weights()) {
    sum += w.squaredNorm();
    count += static_cast<int>(w.size());
  }
  return std::sqrt(sum / count);
}

TrainingRun Train(const config::Scenario& s, const plant::SignalSchedule& pattern, int cycles) {
  ClosedLoop loop = MakeLoop(s, ControllerKind::kNeuralDmc);
  TrainingRun run;
  for (int c = 0; c < cycles; ++c) {
    run.ise.push_back(loop.RunCycle(pattern, true).Total());
    const learner::LearningSupervisor* sup = loop.controller().supervisor();
    if (!sup) continue;
    const learner::SupervisorSettings& set = sup->settings();
    const double weight_limit = std::min(
        set.weight_growth_limit * std::max(sup->last_good_weight_rms(), set.weight_rms_floor),
        set.weight_rms_limit);
    run.weight_ratio =
        std::max(run.weight_ratio, WeightRms(loop.controller().learner().network()) / weight_limit);
    if (sup->windows() > 0 && !sup->paused()) {
      run.training_ratio = std::max(
          run.training_ratio, sup->last_training_rms() /
                                  (set.training_rise_factor *
                                   std::max(sup->lowest_training_rms(), set.training_rms_floor)));
      run.tracking_ratio = std::max(
          run.tracking_ratio,
          sup->last_tracking_rms() /
              (set.tracking_factor * std::max(sup->tracking_reference(), set.tracking_rms_floor)));
    }
  }
  if (const learner::LearningSupervisor* sup = loop.controller().supervisor()) {
    run.triggers = sup->triggers();
    run.reason = sup->last_reason();
    run.paused = sup->paused();
    run.windows = sup->windows();
  }
  return run;
}

std::string Ratios(const std::vector<double>& ise, double dmc_alone) {
  std::string text;
  char buffer[32];
  for (double v : ise) {
    std::snprintf(buffer, sizeof buffer, "%s%.3g", text.empty() ? "" : " ", v / dmc_alone);
    text += buffer;
  }
  return text;
}

class SupervisedLearningTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new config::Scenario(config::LoadScenario(kWoodBerry));
    pattern_ = new plant::SignalSchedule(TrainingPattern(*scenario_));
    dmc_alone_ = DmcAloneIse(*scenario_, *pattern_);
  }
  static void TearDownTestSuite() {
    delete scenario_;
    delete pattern_;
  }
  // The paper's update with its hand scales (the scenario before learner/LEARNING.md's
  // defaults), at η: at η = 1 it diverges, which is what the supervisor is for. The
  // normalised default update does not diverge at η = 1 (LearnerDefaultsTest).
  static config::Scenario AtLearningRate(double eta, bool supervised) {
    config::Scenario s = *scenario_;
    s.learner.update = learner::LearnerUpdate::kPaper;
    s.learner.output_scale = Eigen::Vector2d(0.3, 0.3);
    s.learner.disturbance_scale = Eigen::VectorXd::Constant(1, 0.5);
    s.learner.differences = false;
    s.learner.learning_rate = eta;
    s.learner.supervisor.enabled = supervised;
    return s;
  }
  static config::Scenario* scenario_;
  static plant::SignalSchedule* pattern_;
  static double dmc_alone_;
};
config::Scenario* SupervisedLearningTest::scenario_ = nullptr;
plant::SignalSchedule* SupervisedLearningTest::pattern_ = nullptr;
double SupervisedLearningTest::dmc_alone_ = 0.0;

constexpr int kDivergingCycles = 10;

TEST_F(SupervisedLearningTest, WindowIsTheTrainingCycle) {
  EXPECT_EQ(scenario_->learner.supervisor.window, 300);  // 900 min / 3 min
  EXPECT_TRUE(scenario_->learner.supervisor.enabled);
}

// What the supervisor buys: η = 1 alone makes some cycle far worse than DMC alone.
TEST_F(SupervisedLearningTest, EtaOneWithoutSupervisorIsWorseThanDmcAlone) {
  const TrainingRun run = Train(AtLearningRate(1.0, false), *pattern_, kDivergingCycles);
  const double worst = *std::max_element(run.ise.begin() + 2, run.ise.end());
  std::printf("DMC alone ISE %.6g; eta = 1 without the supervisor, ISE / DMC alone per cycle: %s\n",
              dmc_alone_, Ratios(run.ise, dmc_alone_).c_str());
  EXPECT_GT(worst, 1.2 * dmc_alone_);
}

// With it, from the third cycle on no cycle is worse than 1.2 × DMC alone, and the rollback
// shows.
TEST_F(SupervisedLearningTest, EtaOneWithSupervisorStaysNearDmcAlone) {
  const TrainingRun run = Train(AtLearningRate(1.0, true), *pattern_, kDivergingCycles);
  std::printf("DMC alone ISE %.6g; eta = 1 with the supervisor, ISE / DMC alone per cycle: %s\n",
              dmc_alone_, Ratios(run.ise, dmc_alone_).c_str());
  std::printf("triggers %d (%s), paused %d\n", run.triggers, learner::ToString(run.reason),
              run.paused);
  EXPECT_GE(run.triggers, 1);
  EXPECT_TRUE(run.paused);
  for (std::size_t c = 2; c < run.ise.size(); ++c) {
    EXPECT_LE(run.ise[c], 1.2 * dmc_alone_) << "cycle " << c + 1;
  }
}

// The defaults (learner/LEARNING.md: the model's window, the filtered update, the default
// supervisor) for 150 cycles: no trigger, and no criterion comes near its bound.
TEST_F(SupervisedLearningTest, DefaultSettingsNeverTriggerIn150Cycles) {
  config::Scenario defaults = *scenario_;
  defaults.learner.delays.clear();
  const TrainingRun run = Train(defaults, *pattern_, 150);
  std::printf(
      "150 cycles: triggers %d, windows %d; largest statistic / bound: weight %.3f, "
      "training %.3f, tracking %.3f; ISE / DMC alone, last cycle %.3g\n",
      run.triggers, run.windows, run.weight_ratio, run.training_ratio, run.tracking_ratio,
      run.ise.back() / dmc_alone_);
  EXPECT_EQ(run.triggers, 0);
  EXPECT_EQ(run.windows, 150);
  EXPECT_LT(run.weight_ratio, 1.0);
  EXPECT_LT(run.training_ratio, 1.0);
  EXPECT_LT(run.tracking_ratio, 1.0);

  // The shipped scenario (the paper's window) creeps up by 1.12 × after its best cycle,
  // under tracking_above_best's 1.21 × ISE: no trigger either.
  const TrainingRun paper_window = Train(*scenario_, *pattern_, 150);
  EXPECT_EQ(paper_window.triggers, 0);
  EXPECT_LT(paper_window.tracking_ratio, 1.0);
}

// The learning watch (learner/SUPERVISOR.md, "The learning watch") in the same loop: the
// user's case of an output_scale far too small for the feedforward the plant needs (the
// network sits at its bound while control stays poor) is said, per MV; the shipped scenario
// says nothing.
class LearningWatchLoopTest : public SupervisedLearningTest {
 protected:
  static config::Scenario WithOutputScale(double scale, bool supervised = true) {
    config::Scenario s = *scenario_;
    s.learner.output_scale = Eigen::Vector2d(scale, scale);
    s.learner.supervisor.enabled = supervised;
    return s;
  }
  // Training cycles until the watch first has kOutputAtBound in force (0: never in `cycles`).
  static int CyclesToOutputAtBound(ClosedLoop* loop, int cycles, std::vector<double>* ise) {
    for (int c = 1; c <= cycles; ++c) {
      ise->push_back(loop->RunCycle(*pattern_, true).Total());
      if (loop->controller().watch()->active(learner::kOutputAtBound)) return c;
    }
    return 0;
  }
  static const std::vector<std::string>& MvNames() {
    static const std::vector<std::string> kNames{"reflux", "steam"};
    return kNames;
  }
};

// As the user ran it (nothing rolled back): 0.002 lb/min per unit of tanh, where the feed
// steps need tenths of a lb/min. Both outputs sit at ±1 from the first window on.
TEST_F(LearningWatchLoopTest, AFarTooSmallOutputScaleRaisesOutputAtBoundForBothMvs) {
  ClosedLoop loop = MakeLoop(WithOutputScale(0.002, false), ControllerKind::kNeuralDmc);
  std::vector<double> ise;
  const int cycle = CyclesToOutputAtBound(&loop, 3, &ise);
  const learner::LearningWatch& watch = *loop.controller().watch();
  ASSERT_GT(cycle, 0) << "shares at the bound " << watch.bound_share().transpose();
  EXPECT_EQ(cycle, 1);
  EXPECT_TRUE(watch.at_bound().all()) << watch.bound_share().transpose();
  EXPECT_GT(watch.bound_share().minCoeff(), 0.8);
  const std::string message = watch.Describe(learner::kOutputAtBound, MvNames(),
                                             loop.controller().learner().spec().output_scale);
  std::printf("ISE per cycle %s (DMC alone %.4g); %s\n", Ratios(ise, 1.0).c_str(), dmc_alone_,
              message.c_str());
  for (const char* part : {"MV reflux sat at its bound", "MV steam sat at its bound",
                           "output_scale (0.002) is too small", "raise learner.output_scale"}) {
    EXPECT_NE(message.find(part), std::string::npos) << part << " in: " << message;
  }
}

// With the supervisor (the default), a scale too small is never silent: within a few cycles
// the watch raises output_at_bound (the network saturates and the supervisor sees nothing
// to roll back), or the weights run away and the supervisor rolls back (its log line then
// adds what the watch's window saw at the bound; LoopInstanceTest).
TEST_F(LearningWatchLoopTest, ATooSmallOutputScaleIsNeverSilent) {
  for (const double scale : {0.002, 0.03}) {
    ClosedLoop loop = MakeLoop(WithOutputScale(scale), ControllerKind::kNeuralDmc);
    std::vector<double> ise;
    const int cycle = CyclesToOutputAtBound(&loop, 6, &ise);
    const int rollbacks = loop.controller().supervisor()->triggers();
    std::printf(
        "output_scale %g: ISE per cycle %s; output_at_bound from cycle %d, %d rollback(s)\n", scale,
        Ratios(ise, 1.0).c_str(), cycle, rollbacks);
    EXPECT_TRUE(cycle > 0 || rollbacks > 0) << "output_scale " << scale << ": nothing said";
  }
}

// The shipped scenario learns well: no warning over 10 training cycles (10 windows).
TEST_F(LearningWatchLoopTest, TheShippedScenarioRaisesNothingOverTenCycles) {
  ClosedLoop loop = MakeLoop(*scenario_, ControllerKind::kNeuralDmc);
  std::vector<double> ise;
  double worst_share = 0.0, worst_tracking = 0.0;
  for (int c = 0; c < 10; ++c) {
    ise.push_back(loop.RunCycle(*pattern_, true).Total());
    const learner::LearningWatch& watch = *loop.controller().watch();
    worst_share = std::max(worst_share, watch.bound_share().maxCoeff());
    worst_tracking =
        std::max(worst_tracking, watch.last_tracking_rms() / watch.tracking_reference());
  }
  const learner::LearningWatch& watch = *loop.controller().watch();
  std::printf("ISE per cycle %s; largest share at the bound %.3g, tracking %.3g x the first\n",
              Ratios(ise, 1.0).c_str(), worst_share, worst_tracking);
  EXPECT_EQ(watch.windows(), 10);
  EXPECT_EQ(watch.active_samples(learner::kOutputAtBound), 0u);
  EXPECT_EQ(watch.active_samples(learner::kLearningWorsens), 0u);
}

}  // namespace
}  // namespace neurodmc::experiment
