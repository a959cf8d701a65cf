#include "learner/learning_supervisor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/random.h"
#include "learner/bpp.h"
#include "learner/disturbance_error_learner.h"
#include "tests/support/malloc_counter.h"

namespace neurodmc::learner {
namespace {

using neurodmc::testing::MallocCounter;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The Wood-Berry network: 4-10-2, two CVs.
Mlp MakeNet(std::uint64_t seed = 1, double scale = 0.3) {
  Mlp net({4, 10, 2});
  net.InitializeRandom(seed, scale);
  return net;
}

SupervisorSettings Window(int window) {
  SupervisorSettings settings;
  settings.window = window;
  return settings;
}

// Seeded Gaussian noise by Box-Muller on the portable uniform draw, so a seed gives the same
// samples everywhere.
class Noise {
 public:
  explicit Noise(std::uint64_t seed) : rng_(seed) {}
  double Next() {
    const double u1 = 1.0 - UniformReal(rng_, 0.0, 1.0);  // in (0, 1]
    const double u2 = UniformReal(rng_, 0.0, 1.0);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  void Fill(double sd, Eigen::VectorXd* v) {
    for (Eigen::Index i = 0; i < v->size(); ++i) (*v)[i] = sd * Next();
  }

 private:
  Rng rng_;
};

// Drives a supervisor with Gaussian errors of the given standard deviations, preallocated.
struct Driver {
  explicit Driver(std::uint64_t seed) : noise(seed) {}
  Noise noise;
  Eigen::VectorXd training = Eigen::VectorXd::Zero(2);
  Eigen::VectorXd tracking = Eigen::VectorXd::Zero(2);
  SupervisorVerdict verdict;  // the first rollback of the last Feed()

  // Feeds `samples` samples; returns the index of the first rollback, or -1.
  int Feed(LearningSupervisor* sup, const Mlp& net, int samples, double training_sd,
           double tracking_sd, bool learning = true) {
    int first = -1;
    for (int k = 0; k < samples; ++k) {
      noise.Fill(training_sd, &training);
      noise.Fill(tracking_sd, &tracking);
      const SupervisorVerdict v = sup->Observe({training, tracking, learning}, net);
      if (v.rollback && first < 0) {
        first = k;
        verdict = v;
      }
    }
    return first;
  }
};

bool SameBytes(const std::vector<Eigen::MatrixXd>& a, const std::vector<Eigen::MatrixXd>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t l = 0; l < a.size(); ++l) {
    if (a[l].rows() != b[l].rows() || a[l].cols() != b[l].cols()) return false;
    const std::size_t bytes = static_cast<std::size_t>(a[l].size()) * sizeof(double);
    if (std::memcmp(a[l].data(), b[l].data(), bytes) != 0) return false;
  }
  return true;
}

// A small learning step: every weight moves a little, as back-propagation would move it.
void Nudge(Mlp* net, double amount) {
  for (Eigen::MatrixXd& w : net->mutable_weights()) w.array() += amount;
}

void ExpectInvalid(const SupervisorSettings& settings, const std::string& fragment,
                   int num_cvs = 2) {
  try {
    LearningSupervisor sup(MakeNet(), num_cvs, settings);
    FAIL() << "expected std::invalid_argument containing '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(LearningSupervisorTest, ToStringNamesEveryCriterion) {
  EXPECT_STREQ(ToString(SupervisorCriterion::kNone), "none");
  EXPECT_STREQ(ToString(SupervisorCriterion::kNonFiniteWeights), "non_finite_weights");
  EXPECT_STREQ(ToString(SupervisorCriterion::kWeightsExploded), "weights_exploded");
  EXPECT_STREQ(ToString(SupervisorCriterion::kTrainingErrorRising), "training_error_rising");
  EXPECT_STREQ(ToString(SupervisorCriterion::kTrackingErrorHigh), "tracking_error_high");
}

TEST(LearningSupervisorTest, ConstructorRejectsBadSettings) {
  EXPECT_NO_THROW(LearningSupervisor(MakeNet(), 2, SupervisorSettings{}));
  auto with = [](auto change) {
    SupervisorSettings s;
    change(s);
    return s;
  };
  ExpectInvalid(with([](auto& s) { s.window = 1; }), "window must be at least 2");
  ExpectInvalid(with([](auto& s) { s.weight_growth_limit = 1.0; }), "weight_growth_limit");
  ExpectInvalid(with([](auto& s) { s.weight_growth_limit = kNaN; }), "weight_growth_limit");
  ExpectInvalid(with([](auto& s) { s.weight_rms_floor = 0.0; }), "weight_rms_floor");
  ExpectInvalid(with([](auto& s) { s.weight_rms_limit = -1.0; }), "weight_rms_limit");
  ExpectInvalid(with([](auto& s) { s.training_rise_factor = 0.9; }), "training_rise_factor");
  ExpectInvalid(with([](auto& s) { s.training_rms_floor = -1e-3; }), "training_rms_floor");
  ExpectInvalid(with([](auto& s) { s.tracking_factor = 1.0; }), "tracking_factor");
  ExpectInvalid(with([](auto& s) { s.tracking_reference = -1.0; }), "tracking_reference");
  ExpectInvalid(
      with([](auto& s) { s.tracking_reference = std::numeric_limits<double>::infinity(); }),
      "tracking_reference");
  ExpectInvalid(with([](auto& s) { s.tracking_rms_floor = kNaN; }), "tracking_rms_floor");
  ExpectInvalid(with([](auto& s) { s.cv_scale = Eigen::Vector3d(1, 1, 1); }),
                "cv_scale has 3 entries but there are 2 CVs");
  ExpectInvalid(with([](auto& s) { s.cv_scale = Eigen::Vector2d(1, 0); }), "cv_scale[1]");
  ExpectInvalid(SupervisorSettings{}, "num_cvs must be at least 1", 0);

  Mlp bad = MakeNet();
  bad.mutable_weights()[1](0, 3) = kNaN;
  EXPECT_THROW(LearningSupervisor(bad, 2), std::invalid_argument);
}

TEST(LearningSupervisorTest, NonFiniteWeightTriggersAtOnceAndRestoresTheLastGoodBytes) {
  Mlp net = MakeNet();
  LearningSupervisor sup(net, 2, Window(50));
  Driver drive(7);
  // Three windows of slow learning, each better than the last: each snapshots.
  for (int w = 0; w < 3; ++w) {
    Nudge(&net, 1e-3);
    ASSERT_EQ(drive.Feed(&sup, net, 50, 0.05, 0.1 / (1 + w)), -1);
  }
  ASSERT_EQ(sup.windows(), 3);
  ASSERT_EQ(sup.last_good_window(), 3);
  const std::vector<Eigen::MatrixXd> good = net.weights();
  ASSERT_TRUE(SameBytes(sup.last_good_weights(), good));

  // Learning goes on mid-window, then one weight turns NaN: the very sample triggers.
  Nudge(&net, 1e-3);
  ASSERT_EQ(drive.Feed(&sup, net, 4, 0.05, 0.1), -1);
  net.mutable_weights()[0](3, 2) = kNaN;
  EXPECT_EQ(drive.Feed(&sup, net, 1, 0.05, 0.1), 0);
  EXPECT_TRUE(drive.verdict.rollback);
  EXPECT_EQ(drive.verdict.criterion, SupervisorCriterion::kNonFiniteWeights);
  EXPECT_TRUE(sup.paused());
  EXPECT_EQ(sup.triggers(), 1);
  EXPECT_EQ(sup.last_reason(), SupervisorCriterion::kNonFiniteWeights);

  sup.RestoreLastGood(&net);
  EXPECT_TRUE(SameBytes(net.weights(), good));

  // An infinite weight is non-finite too.
  LearningSupervisor other(net, 2, Window(10));
  net.mutable_weights()[1](1, 1) = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(drive.Feed(&other, net, 1, 0.05, 0.1), 0);
  EXPECT_EQ(drive.verdict.criterion, SupervisorCriterion::kNonFiniteWeights);
}

TEST(LearningSupervisorTest, ExplodingWeightsTrigger) {
  Driver drive(3);
  // Tiny initial weights (U_n ≈ 0, RMS ≈ 0.006): the bound is 10 × the floor 0.05 = 0.5,
  // so the first fast blow-up is caught, while normal growth to RMS 0.4 is not.
  {
    Mlp net = MakeNet(1, 0.01);
    LearningSupervisor sup(net, 2, Window(10));
    for (Eigen::MatrixXd& w : net.mutable_weights()) w.setConstant(0.4);
    ASSERT_EQ(drive.Feed(&sup, net, 5, 0.05, 0.1), -1);
    for (Eigen::MatrixXd& w : net.mutable_weights()) w.setConstant(0.6);
    EXPECT_EQ(drive.Feed(&sup, net, 5, 0.05, 0.1), 0);
    EXPECT_EQ(drive.verdict.criterion, SupervisorCriterion::kWeightsExploded);
    EXPECT_DOUBLE_EQ(drive.verdict.value, 0.6);
    EXPECT_DOUBLE_EQ(drive.verdict.limit, 10.0 * 0.05);
    EXPECT_TRUE(sup.paused());
  }
  // Above the floor the bound is 10 × the last good weights' RMS.
  {
    Mlp net = MakeNet(2, 1.0);
    for (Eigen::MatrixXd& w : net.mutable_weights()) w.setConstant(1.0);
    LearningSupervisor sup(net, 2, Window(10));
    EXPECT_DOUBLE_EQ(sup.last_good_weight_rms(), 1.0);
    for (Eigen::MatrixXd& w : net.mutable_weights()) w.setConstant(9.5);
    EXPECT_EQ(drive.Feed(&sup, net, 5, 0.05, 0.1), -1);          // no window end: no new snapshot
    for (Eigen::MatrixXd& w : net.mutable_weights()) w *= -1.1;  // RMS 10.45
    EXPECT_EQ(drive.Feed(&sup, net, 1, 0.05, 0.1), 0);
    EXPECT_EQ(drive.verdict.criterion, SupervisorCriterion::kWeightsExploded);
    EXPECT_DOUBLE_EQ(drive.verdict.limit, 10.0);
  }
  // The absolute cap holds even when the relative bound is wider.
  {
    SupervisorSettings capped = Window(10);
    capped.weight_rms_limit = 2.0;
    Mlp net = MakeNet();
    for (Eigen::MatrixXd& w : net.mutable_weights()) w.setConstant(1.0);
    LearningSupervisor sup(net, 2, capped);
    for (Eigen::MatrixXd& w : net.mutable_weights()) w.setConstant(2.5);
    EXPECT_EQ(drive.Feed(&sup, net, 1, 0.05, 0.1), 0);
    EXPECT_EQ(drive.verdict.criterion, SupervisorCriterion::kWeightsExploded);
    EXPECT_DOUBLE_EQ(drive.verdict.limit, 2.0);
  }
}

TEST(LearningSupervisorTest, CatchesARealLearnerBlowingUpAndRestoresItsStartWeights) {
  // Disturbance error learning at a far too large η on a persistent ΔU_d: the weights run
  // away within a few samples, long before a window ends.
  Bpp bpp(BppSpec{{0, 1, 2, 3}, Eigen::VectorXd::Constant(1, 0.5)});
  DisturbanceErrorLearner learner(MakeNet(1, 0.01), bpp,
                                  LearnerSpec{20.0, Eigen::VectorXd::Constant(2, 0.3)});
  const std::vector<Eigen::MatrixXd> start = learner.network().weights();
  LearningSupervisor sup(learner.network(), 2);  // the defaults
  Rng rng(5);
  Eigen::VectorXd d(1), delta_u_d(2), u_network(2), training(2);
  const Eigen::VectorXd tracking = Eigen::VectorXd::Constant(2, 0.1);
  int rollback_at = -1;
  SupervisorVerdict verdict;
  for (int k = 0; k < 200 && rollback_at < 0; ++k) {
    d[0] = UniformReal(rng, -0.5, 0.5);
    delta_u_d << 0.2, -0.2;
    learner.Step(d, delta_u_d, true, u_network);
    training = delta_u_d.cwiseQuotient(learner.spec().output_scale);
    verdict = sup.Observe({training, tracking, true}, learner.network());
    if (verdict.rollback) rollback_at = k;
  }
  ASSERT_GE(rollback_at, 1);
  EXPECT_LT(rollback_at, 50);
  EXPECT_EQ(verdict.criterion, SupervisorCriterion::kWeightsExploded);
  sup.RestoreLastGood(&learner.mutable_network());
  EXPECT_TRUE(SameBytes(learner.network().weights(), start));
}

TEST(LearningSupervisorTest, TrainingErrorRisingByHalfPerWindowTriggersInTheFifthWindow) {
  // RMS 0.01 · 1.5^w in window w: against the lowest (window 0) with factor 4, window 3 is
  // at 3.4 and passes, window 4 (the fifth) at 5.1 trips, on its last sample.
  const int window = 100;
  const Mlp net = MakeNet();
  LearningSupervisor sup(net, 2, Window(window));
  Driver drive(11);
  int rollback_at = -1;
  for (int w = 0; w < 8 && rollback_at < 0; ++w) {
    const int k = drive.Feed(&sup, net, window, 0.01 * std::pow(1.5, w), 0.1);
    if (k >= 0) rollback_at = w * window + k;
  }
  EXPECT_EQ(rollback_at, 5 * window - 1);
  EXPECT_EQ(drive.verdict.criterion, SupervisorCriterion::kTrainingErrorRising);
  EXPECT_NEAR(drive.verdict.limit, 4.0 * 0.01, 0.1 * 4.0 * 0.01);
  EXPECT_EQ(sup.windows(), 5);
}

TEST(LearningSupervisorTest, DecayingOrStationaryNoisyErrorsNeverTrigger) {
  const int window = 100;
  const int windows = 150;
  const Mlp net = MakeNet();
  // Decaying noisily, as ΔU_d does while the network learns: down 50 times over the run,
  // each window's level jittered by ±30 %, onto a measurement-noise floor.
  {
    LearningSupervisor sup(net, 2, Window(window));
    Driver drive(21);
    Rng jitter(22);
    for (int w = 0; w < windows; ++w) {
      const double level = 0.2 * std::exp(-w / 38.0) * UniformReal(jitter, 0.7, 1.3) + 0.002;
      ASSERT_EQ(drive.Feed(&sup, net, window, level, 0.1 * UniformReal(jitter, 0.7, 1.3)), -1)
          << "window " << w;
    }
    EXPECT_EQ(sup.windows(), windows);
    EXPECT_EQ(sup.triggers(), 0);
    EXPECT_LT(sup.lowest_training_rms(), 0.01);  // it did decay
  }
  // Stationary noise.
  {
    LearningSupervisor sup(net, 2, Window(window));
    Driver drive(23);
    EXPECT_EQ(drive.Feed(&sup, net, window * windows, 0.05, 0.1), -1);
    EXPECT_EQ(sup.windows(), windows);
  }
}

TEST(LearningSupervisorTest, TrackingWindowThreeTimesTheReferenceTriggersAndTenPercentDoesNot) {
  const int window = 100;
  const Mlp net = MakeNet();
  LearningSupervisor sup(net, 2, Window(window));
  Driver drive(31);
  ASSERT_EQ(drive.Feed(&sup, net, window, 0.02, 0.1), -1);  // the reference window
  EXPECT_NEAR(sup.tracking_reference(), 0.1, 0.01);
  ASSERT_EQ(drive.Feed(&sup, net, 10 * window, 0.02, 0.11), -1);  // 1.1 × for ten windows
  EXPECT_EQ(drive.Feed(&sup, net, window, 0.02, 0.3), window - 1);
  EXPECT_EQ(drive.verdict.criterion, SupervisorCriterion::kTrackingErrorHigh);
  EXPECT_NEAR(drive.verdict.value, 0.3, 0.03);
  EXPECT_DOUBLE_EQ(drive.verdict.limit, 2.0 * sup.tracking_reference());
}

// Drift (learner/LEARNING.md): windows that improve and then creep back up. The best
// window's weights are the last good ones; a window 1.1 × its RMS (1.21 × its ISE) trips
// tracking_above_best, far below tracking_error_high's 2 × the first window, when it
// happens in tracking_best_windows (3) windows in a row.
TEST(LearningSupervisorTest, TrackingAboveTheBestWindowTriggersOnlyWhenSet) {
  const int window = 100;
  const Mlp net = MakeNet();
  SupervisorSettings settings = Window(window);
  for (double factor : {0.0, 1.1}) {
    settings.tracking_best_factor = factor;
    LearningSupervisor sup(net, 2, settings);
    Driver drive(37);
    ASSERT_EQ(drive.Feed(&sup, net, window, 0.02, 0.2), -1);         // the reference
    ASSERT_EQ(drive.Feed(&sup, net, window, 0.02, 0.1), -1);         // the best
    ASSERT_EQ(drive.Feed(&sup, net, window, 0.02, 0.105), -1);       // 1.05 × the best
    ASSERT_EQ(drive.Feed(&sup, net, window, 0.02, 0.13), -1);        // 1.3 ×, once
    ASSERT_EQ(drive.Feed(&sup, net, window, 0.02, 0.1), -1);         // back at the best
    ASSERT_EQ(drive.Feed(&sup, net, 2 * window, 0.02, 0.13), -1);    // twice in a row
    const int rollback = drive.Feed(&sup, net, window, 0.02, 0.13);  // the third
    if (factor == 0.0) {
      EXPECT_EQ(rollback, -1) << "off by default";
      continue;
    }
    EXPECT_EQ(rollback, window - 1);
    EXPECT_EQ(drive.verdict.criterion, SupervisorCriterion::kTrackingAboveBest);
    EXPECT_EQ(sup.last_good_window(), 2) << "the best window's weights are restored";
    EXPECT_NEAR(drive.verdict.limit, 1.1 * 0.1, 0.01);
    EXPECT_EQ(sup.windows(), 8);
  }
  settings.tracking_best_windows = 0;
  EXPECT_THROW(LearningSupervisor(net, 2, settings), std::invalid_argument);
  settings.tracking_best_windows = 3;
  settings.tracking_best_factor = 0.5;
  EXPECT_THROW(LearningSupervisor(net, 2, settings), std::invalid_argument);
}

TEST(LearningSupervisorTest, GivenTrackingReferenceAppliesFromTheFirstWindow) {
  SupervisorSettings settings = Window(50);
  settings.tracking_reference = 0.1;
  const Mlp net = MakeNet();
  LearningSupervisor sup(net, 2, settings);
  Driver drive(32);
  EXPECT_EQ(drive.Feed(&sup, net, 50, 0.02, 0.3), 49);
  EXPECT_EQ(drive.verdict.criterion, SupervisorCriterion::kTrackingErrorHigh);
  EXPECT_DOUBLE_EQ(drive.verdict.limit, 0.2);
}

TEST(LearningSupervisorTest, CvScaleWeightsEachCv) {
  // Reference: CV 1 alone at 1. Then CV 2 alone at 15: unscaled that is 15 ×, with
  // cv_scale 10 for CV 2 it is 1.5 × and passes.
  const Mlp net = MakeNet();
  const Eigen::VectorXd training = Eigen::VectorXd::Constant(2, 0.01);
  const Eigen::Vector2d first(1.0, 0.0), second(0.0, 15.0);
  for (const bool scaled : {false, true}) {
    SupervisorSettings settings = Window(10);
    if (scaled) settings.cv_scale = Eigen::Vector2d(1.0, 10.0);
    LearningSupervisor sup(net, 2, settings);
    for (int k = 0; k < 10; ++k) ASSERT_FALSE(sup.Observe({training, first, true}, net).rollback);
    bool rollback = false;
    for (int k = 0; k < 10; ++k) rollback |= sup.Observe({training, second, true}, net).rollback;
    EXPECT_EQ(rollback, !scaled) << "scaled " << scaled;
  }
}

TEST(LearningSupervisorTest, PausedUntilResumeAndResumeRestartsTheWindows) {
  const int window = 20;
  Mlp net = MakeNet();
  LearningSupervisor sup(net, 2, Window(window));
  Driver drive(41);
  ASSERT_EQ(drive.Feed(&sup, net, window, 0.02, 0.1), -1);
  ASSERT_EQ(drive.Feed(&sup, net, window, 0.02, 0.5), window - 1);
  ASSERT_TRUE(sup.paused());
  ASSERT_EQ(sup.triggers(), 1);

  // Paused: neither bad errors nor NaN weights trigger again.
  EXPECT_EQ(drive.Feed(&sup, net, 5 * window, 1.0, 5.0), -1);
  Mlp broken = net;
  broken.mutable_weights()[0](0, 0) = kNaN;
  EXPECT_EQ(drive.Feed(&sup, broken, 3, 0.02, 0.1), -1);
  EXPECT_EQ(sup.triggers(), 1);
  EXPECT_TRUE(sup.paused());
  EXPECT_EQ(sup.last_reason(), SupervisorCriterion::kTrackingErrorHigh);

  // Resume from other weights: they become the last good ones, and the windows start again,
  // so the new reference is the next window's (a level that tripped before now passes).
  Nudge(&net, 0.01);
  sup.Resume(net);
  EXPECT_FALSE(sup.paused());
  EXPECT_EQ(sup.windows(), 0);
  EXPECT_EQ(sup.last_good_window(), 0);
  EXPECT_TRUE(SameBytes(sup.last_good_weights(), net.weights()));
  EXPECT_EQ(drive.Feed(&sup, net, window - 1, 0.02, 0.5), -1);
  EXPECT_EQ(sup.windows(), 0);
  EXPECT_EQ(drive.Feed(&sup, net, 4 * window + 1, 0.02, 0.5), -1);
  EXPECT_EQ(sup.windows(), 5);
  EXPECT_NEAR(sup.tracking_reference(), 0.5, 0.1);
  // And it watches again.
  EXPECT_EQ(drive.Feed(&sup, net, window, 0.02, 2.0), window - 1);
  EXPECT_EQ(sup.triggers(), 2);
}

TEST(LearningSupervisorTest, ResumeKeepsTheSnapshotWhenTheCurrentWeightsAreBroken) {
  Mlp net = MakeNet();
  LearningSupervisor sup(net, 2, Window(10));
  Driver drive(42);
  const std::vector<Eigen::MatrixXd> good = net.weights();
  net.mutable_weights()[1](0, 0) = kNaN;
  ASSERT_EQ(drive.Feed(&sup, net, 1, 0.02, 0.1), 0);
  sup.Resume(net);  // the operator resumed without restoring
  EXPECT_TRUE(SameBytes(sup.last_good_weights(), good));
  EXPECT_EQ(drive.Feed(&sup, net, 1, 0.02, 0.1), 0);
  EXPECT_EQ(drive.verdict.criterion, SupervisorCriterion::kNonFiniteWeights);
  sup.RestoreLastGood(&net);
  EXPECT_TRUE(SameBytes(net.weights(), good));
}

TEST(LearningSupervisorTest, SnapshotOnlyOfWindowsNoWorseThanTheLastGood) {
  const int window = 10;
  Mlp net = MakeNet();
  LearningSupervisor sup(net, 2, Window(window));
  const Eigen::VectorXd training = Eigen::VectorXd::Constant(2, 0.01);
  auto run_window = [&](double tracking) {
    const Eigen::VectorXd e = Eigen::VectorXd::Constant(2, tracking);
    for (int k = 0; k < window; ++k) ASSERT_FALSE(sup.Observe({training, e, true}, net).rollback);
  };
  Nudge(&net, 0.01);
  run_window(1.0);
  const std::vector<Eigen::MatrixXd> first = net.weights();
  EXPECT_EQ(sup.last_good_window(), 1);
  Nudge(&net, 0.01);
  run_window(1.5);  // passes the checks (< 2 ×) but is worse: no snapshot
  EXPECT_EQ(sup.last_good_window(), 1);
  EXPECT_TRUE(SameBytes(sup.last_good_weights(), first));
  Nudge(&net, 0.01);
  run_window(0.8);
  EXPECT_EQ(sup.last_good_window(), 3);
  EXPECT_TRUE(SameBytes(sup.last_good_weights(), net.weights()));
}

TEST(LearningSupervisorTest, OnlyConsecutiveLearningSamplesMakeAWindow) {
  const Mlp net = MakeNet();
  LearningSupervisor sup(net, 2, Window(10));
  Driver drive(51);
  drive.Feed(&sup, net, 9, 0.02, 0.1);
  drive.Feed(&sup, net, 1, 0.02, 0.1, /*learning=*/false);  // drops the partial window
  drive.Feed(&sup, net, 9, 0.02, 0.1);
  EXPECT_EQ(sup.windows(), 0);
  drive.Feed(&sup, net, 1, 0.02, 0.1);
  EXPECT_EQ(sup.windows(), 1);
  // Without learning, errors do not count, however large.
  EXPECT_EQ(drive.Feed(&sup, net, 100, 10.0, 10.0, /*learning=*/false), -1);
  EXPECT_EQ(sup.windows(), 1);
}

TEST(LearningSupervisorTest, NonFiniteErrorsTripTheWindow) {
  const Mlp net = MakeNet();
  LearningSupervisor sup(net, 2, Window(10));
  const Eigen::Vector2d fine(0.01, 0.01), bad(kNaN, 0.0);
  for (int k = 0; k < 9; ++k) ASSERT_FALSE(sup.Observe({fine, fine, true}, net).rollback);
  const SupervisorVerdict v = sup.Observe({bad, fine, true}, net);
  EXPECT_TRUE(v.rollback);
  EXPECT_EQ(v.criterion, SupervisorCriterion::kTrainingErrorRising);
}

TEST(LearningSupervisorTest, DisabledNeverTriggers) {
  SupervisorSettings settings = Window(10);
  settings.enabled = false;
  Mlp net = MakeNet();
  LearningSupervisor sup(net, 2, settings);
  Driver drive(61);
  net.mutable_weights()[0](0, 0) = kNaN;
  EXPECT_EQ(drive.Feed(&sup, net, 100, 10.0, 10.0), -1);
  EXPECT_EQ(sup.triggers(), 0);
  EXPECT_EQ(sup.windows(), 0);
}

TEST(LearningSupervisorTest, ObserveRestoreAndResumeAllocateNothing) {
  if (!MallocCounter::supported()) GTEST_SKIP() << "no allocation hook under this sanitizer";
  const int window = 20;
  Mlp net = MakeNet();
  LearningSupervisor sup(net, 2, Window(window));
  Driver drive(71);
  drive.Feed(&sup, net, 3 * window, 0.02, 0.1);  // warm-up: windows, snapshots
  ASSERT_EQ(sup.windows(), 3);
  int first_rollback = -1;
  int windows_after_resume = 0;
  {
    MallocCounter counter;
    for (int w = 0; w < 5; ++w) {
      Nudge(&net, 1e-4);
      drive.Feed(&sup, net, window, 0.02, 0.1);  // window ends with snapshots
    }
    first_rollback = drive.Feed(&sup, net, window, 0.02, 1.0);  // a trigger
    sup.RestoreLastGood(&net);
    sup.Resume(net);
    drive.Feed(&sup, net, 2 * window, 0.02, 0.1);
    windows_after_resume = sup.windows();
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_EQ(first_rollback, window - 1);
  EXPECT_EQ(windows_after_resume, 2);
}

}  // namespace
}  // namespace neurodmc::learner
