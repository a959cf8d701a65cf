#include "learner/learning_watch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/random.h"
#include "tests/support/malloc_counter.h"

namespace neurodmc::learner {
namespace {

using neurodmc::testing::MallocCounter;

constexpr int kWindow = 100;

WatchSettings Window(int window = kWindow) {
  WatchSettings settings;
  settings.window = window;
  return settings;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Feeds a watch of two MVs and two CVs, preallocated; remembers the events of every sample.
struct Driver {
  Eigen::VectorXd output = Eigen::VectorXd::Zero(2);
  Eigen::VectorXd training = Eigen::VectorXd::Constant(2, 0.1);
  Eigen::VectorXd tracking = Eigen::VectorXd::Constant(2, 1.0);
  LearningWarnings raised = 0, cleared = 0;   // over the last Feed()
  int first_raised = -1, first_cleared = -1;  // sample of the last Feed(), -1: none

  // `samples` samples; the first `at_bound` of them with MV 1's output at ±0.99 (MV 2 at
  // 0.1, the others both at 0.1).
  void Feed(LearningWatch* watch, int samples, int at_bound = 0, bool learning = true) {
    raised = cleared = 0;
    first_raised = first_cleared = -1;
    for (int k = 0; k < samples; ++k) {
      output[0] = k < at_bound ? (k % 2 == 0 ? 0.99 : -0.99) : 0.1;
      output[1] = 0.1;
      const WatchEvents events = watch->Observe({output, training, tracking, learning});
      if (events.raised != 0 && first_raised < 0) first_raised = k;
      if (events.cleared != 0 && first_cleared < 0) first_cleared = k;
      raised |= events.raised;
      cleared |= events.cleared;
    }
  }
};

TEST(LearningWatchTest, NamesEveryWarning) {
  EXPECT_STREQ(ToString(kOutputAtBound), "output_at_bound");
  EXPECT_STREQ(ToString(kLearningWorsens), "learning_worsens");
  EXPECT_EQ(kOutputAtBound, 1u);  // the wire's bits (idl/controller_status.idl)
  EXPECT_EQ(kLearningWorsens, 2u);
}

TEST(LearningWatchTest, SaturationIsDetectedAtTheWindowsEndAndNamedPerMv) {
  LearningWatch watch(2, 2, Window());
  Driver drive;
  drive.Feed(&watch, kWindow, 87);  // 87 % of the window at the bound, in either sign
  EXPECT_EQ(drive.raised, kOutputAtBound);
  EXPECT_EQ(drive.first_raised, kWindow - 1) << "judged at the window's end, not before";
  EXPECT_EQ(watch.warnings(), kOutputAtBound);
  EXPECT_TRUE(watch.at_bound()[0]);
  EXPECT_FALSE(watch.at_bound()[1]);
  EXPECT_DOUBLE_EQ(watch.bound_share()[0], 0.87);
  EXPECT_DOUBLE_EQ(watch.bound_share()[1], 0.0);

  const std::string message =
      watch.Describe(kOutputAtBound, {"reflux", "steam"}, Eigen::Vector2d(0.5, 0.3));
  EXPECT_TRUE(Contains(message,
                       "MV reflux sat at its bound (|tanh| ≥ 0.95) for 87 % of the "
                       "last 100 samples"))
      << message;
  EXPECT_TRUE(Contains(message, "output_scale (0.5) is too small")) << message;
  EXPECT_TRUE(Contains(message, "raise learner.output_scale")) << message;
  EXPECT_FALSE(Contains(message, "steam")) << "MV 2 was not at its bound: " << message;
  // Without names, the MVs are numbered from 1.
  EXPECT_TRUE(Contains(watch.Describe(kOutputAtBound, {}, Eigen::Vector2d(0.5, 0.3)), "MV 1 "));

  // A second saturated window keeps it: no event, and the count goes on.
  drive.Feed(&watch, kWindow, kWindow);
  EXPECT_EQ(drive.raised | drive.cleared, 0u);
  EXPECT_EQ(watch.active_samples(kOutputAtBound), static_cast<std::uint64_t>(kWindow + 1));
  EXPECT_EQ(watch.active_samples(kLearningWorsens), 0u);
}

TEST(LearningWatchTest, SaturationUpToTheShareIsNotRaised) {
  LearningWatch watch(2, 2, Window());
  Driver drive;
  drive.Feed(&watch, kWindow, 40);
  drive.Feed(&watch, kWindow, kWindow / 2);  // exactly half: "more than half" is not met
  EXPECT_EQ(drive.raised, 0u);
  EXPECT_EQ(watch.warnings(), 0u);
  EXPECT_DOUBLE_EQ(watch.bound_share()[0], 0.5);
  EXPECT_FALSE(watch.at_bound()[0]);
  // An output just under the bound never counts.
  Driver under;
  under.output.setConstant(0.9499);
  for (int k = 0; k < kWindow; ++k) {
    (void)watch.Observe({under.output, under.training, under.tracking, true});
  }
  EXPECT_EQ(watch.bound_share()[0], 0.0);
}

TEST(LearningWatchTest, SaturationClearsAfterAGoodWindow) {
  LearningWatch watch(2, 2, Window());
  Driver drive;
  drive.Feed(&watch, kWindow, kWindow);
  ASSERT_EQ(watch.warnings(), kOutputAtBound);
  drive.Feed(&watch, kWindow, 10);  // 10 %: the condition is gone
  EXPECT_EQ(drive.cleared, kOutputAtBound);
  EXPECT_EQ(drive.first_cleared, kWindow - 1);
  EXPECT_EQ(watch.warnings(), 0u);
  EXPECT_FALSE(watch.at_bound().any());
  EXPECT_TRUE(watch.ever_at_bound()[0]);
  EXPECT_FALSE(watch.ever_at_bound()[1]);
  // In force from the sample that raised it up to the one that cleared it.
  EXPECT_EQ(watch.active_samples(kOutputAtBound), static_cast<std::uint64_t>(kWindow));
  EXPECT_TRUE(Contains(watch.DescribeClear(kOutputAtBound), "output_at_bound cleared"));
}

// For a stop before the window's end (a rollback): what the window under way saw.
TEST(LearningWatchTest, DescribesTheWindowUnderWay) {
  LearningWatch watch(2, 2, Window());
  Driver drive;
  drive.Feed(&watch, 20, 7);
  EXPECT_EQ(watch.window_samples(), 20);
  const std::string seen =
      watch.DescribeWindowSoFar({"reflux", "steam"}, Eigen::Vector2d(0.002, 0.3));
  EXPECT_EQ(seen,
            "the network's output for MV reflux was at its bound (|tanh| ≥ 0.95) on 7 of the last "
            "20 learning samples: its output_scale (0.002) may be too small for the feedforward "
            "this plant needs");
  drive.Feed(&watch, 1, 0, false);  // the window is dropped
  EXPECT_EQ(watch.DescribeWindowSoFar({}, Eigen::Vector2d(0.002, 0.3)), "");
}

TEST(LearningWatchTest, PartialWindowsWithoutLearningAreDroppedAndAWholeOneClears) {
  LearningWatch watch(2, 2, Window());
  Driver drive;
  drive.Feed(&watch, kWindow - 1, kWindow);
  drive.Feed(&watch, 1, 1, false);  // a gap: the 99 saturated samples are dropped
  drive.Feed(&watch, kWindow / 2, kWindow);
  drive.Feed(&watch, kWindow / 2);  // 50 of 100 at the bound: not more than half
  EXPECT_EQ(watch.warnings(), 0u);
  EXPECT_EQ(watch.windows(), 1);

  drive.Feed(&watch, kWindow, kWindow);
  ASSERT_EQ(watch.warnings(), kOutputAtBound);
  drive.Feed(&watch, kWindow - 1, kWindow, false);
  EXPECT_EQ(watch.warnings(), kOutputAtBound) << "cleared before a whole window without learning";
  drive.Feed(&watch, 1, 1, false);
  EXPECT_EQ(drive.cleared, kOutputAtBound);
  EXPECT_EQ(watch.warnings(), 0u);
  EXPECT_TRUE(Contains(watch.DescribeClear(kOutputAtBound), "learning was off"));
}

TEST(LearningWatchTest, TrackingWorseThanTheFirstWindowTwiceInARowIsRaised) {
  LearningWatch watch(2, 2, Window());
  Driver drive;
  drive.Feed(&watch, kWindow);  // the reference: RMS 1
  EXPECT_DOUBLE_EQ(watch.tracking_reference(), 1.0);
  drive.tracking.setConstant(1.5);  // 1.5 × the reference, above 1.2 ×
  drive.Feed(&watch, kWindow);
  EXPECT_EQ(drive.raised, 0u) << "one worse window is not enough";
  EXPECT_EQ(watch.worse_windows(), 1);
  drive.Feed(&watch, kWindow);
  EXPECT_EQ(drive.raised, kLearningWorsens);
  EXPECT_EQ(drive.first_raised, kWindow - 1);
  EXPECT_TRUE(watch.last_tracking_worse());
  const std::string message = watch.Describe(kLearningWorsens, {}, Eigen::Vector2d(0.3, 0.3));
  EXPECT_TRUE(Contains(message, "learning makes control worse")) << message;
  EXPECT_TRUE(Contains(message, "1.5 × that of the first learning window")) << message;

  drive.tracking.setConstant(1.1);  // within 1.2 × again
  drive.Feed(&watch, kWindow);
  EXPECT_EQ(drive.cleared, kLearningWorsens);
  EXPECT_EQ(watch.warnings(), 0u);
  EXPECT_TRUE(Contains(watch.DescribeClear(kLearningWorsens), "learning_worsens cleared"));
  EXPECT_EQ(watch.active_samples(kLearningWorsens), static_cast<std::uint64_t>(kWindow));
}

TEST(LearningWatchTest, RisingDeltaUdAtTheBoundIsRaisedAndNotWithoutTheBound) {
  Driver drive;
  {
    LearningWatch watch(2, 2, Window());
    for (int w = 0; w < 4; ++w) {
      drive.training.setConstant(0.1 * std::pow(1.3, w));
      drive.Feed(&watch, kWindow);  // never at the bound
    }
    EXPECT_EQ(watch.warnings(), 0u);
  }
  LearningWatch watch(2, 2, Window());
  for (int w = 0; w < 3; ++w) {
    drive.training.setConstant(0.1 * std::pow(1.3, w));  // 1.3 × per window, above 1.1 ×
    drive.Feed(&watch, kWindow, kWindow);
  }
  EXPECT_EQ(watch.warnings(), kOutputAtBound | kLearningWorsens);
  EXPECT_TRUE(watch.last_training_rose());
  EXPECT_FALSE(watch.last_tracking_worse());
  const std::string message = watch.Describe(kLearningWorsens, {}, Eigen::Vector2d(0.3, 0.3));
  EXPECT_TRUE(Contains(message, "rose 1.3 × over the window before")) << message;
}

// Seeded Gaussian noise (Box-Muller on the portable uniform draw).
double Gaussian(Rng& rng) {
  const double u1 = 1.0 - UniformReal(rng, 0.0, 1.0);
  const double u2 = UniformReal(rng, 0.0, 1.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

TEST(LearningWatchTest, SteadyOrImprovingNoisyLearningRaisesNothing) {
  for (const double trend : {1.0, 0.97}) {  // per window: steady, then improving
    LearningWatch watch(2, 2, Window(300));
    Rng rng(5);
    Eigen::VectorXd output(2), training(2), tracking(2);
    double sd = 1.0;
    for (int w = 0; w < 20; ++w, sd *= trend) {
      for (int k = 0; k < 300; ++k) {
        for (int i = 0; i < 2; ++i) {
          output[i] = std::tanh(0.8 * Gaussian(rng));  // |O| ≥ 0.95 on ~2 % of the samples
          training[i] = 0.05 * sd * Gaussian(rng);
          tracking[i] = sd * Gaussian(rng);
        }
        const WatchEvents events = watch.Observe({output, training, tracking, true});
        ASSERT_FALSE(events.any()) << "trend " << trend << ", window " << w << ", sample " << k;
      }
    }
    EXPECT_EQ(watch.windows(), 20);
    EXPECT_EQ(watch.active_samples(kOutputAtBound) + watch.active_samples(kLearningWorsens), 0u);
  }
}

TEST(LearningWatchTest, RestartTakesANewReference) {
  LearningWatch watch(2, 2, Window());
  Driver drive;
  drive.Feed(&watch, kWindow);
  drive.tracking.setConstant(2.0);
  drive.Feed(&watch, 2 * kWindow);
  ASSERT_EQ(watch.warnings(), kLearningWorsens);
  watch.Restart();  // new weights: the next window is the reference
  EXPECT_EQ(watch.warnings(), kLearningWorsens) << "in force until a window judges it";
  drive.Feed(&watch, kWindow);
  EXPECT_EQ(drive.cleared, kLearningWorsens);
  EXPECT_DOUBLE_EQ(watch.tracking_reference(), 2.0);
}

TEST(LearningWatchTest, CvScaleWeighsTheTrackingError) {
  WatchSettings settings = Window();
  settings.cv_scale = Eigen::Vector2d(1.0, 10.0);
  LearningWatch watch(2, 2, settings);
  Driver drive;
  drive.tracking << 1.0, 1.0;
  drive.Feed(&watch, kWindow);
  drive.tracking << 1.0, 5.0;  // CV 2's error ×5, but it counts a tenth
  drive.Feed(&watch, 3 * kWindow);
  EXPECT_EQ(watch.warnings(), 0u);  // RMS sqrt((1 + 0.25) / 2) / sqrt((1 + 0.01) / 2) = 1.11
}

TEST(LearningWatchTest, TakesWhatItLeavesToTheSupervisorFromIt) {
  SupervisorSettings supervisor;
  supervisor.window = 321;
  supervisor.cv_scale = Eigen::Vector2d(2.0, 3.0);
  supervisor.tracking_reference = 0.7;
  const WatchSettings resolved = ResolveWatchSettings({}, supervisor);
  EXPECT_EQ(resolved.window, 321);
  EXPECT_EQ(resolved.cv_scale, supervisor.cv_scale);
  EXPECT_EQ(resolved.tracking_reference, 0.7);
  WatchSettings own = Window(50);
  own.cv_scale = Eigen::Vector2d(1.0, 1.0);
  own.tracking_reference = 0.2;
  const WatchSettings kept = ResolveWatchSettings(own, supervisor);
  EXPECT_EQ(kept.window, 50);
  EXPECT_EQ(kept.cv_scale, own.cv_scale);
  EXPECT_EQ(kept.tracking_reference, 0.2);
}

TEST(LearningWatchTest, RejectsSettingsOutOfRangeByName) {
  const auto message_of = [](WatchSettings settings, int num_cvs = 2) {
    try {
      LearningWatch watch(2, num_cvs, settings);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_TRUE(Contains(message_of({}), "window must be at least 2")) << message_of({});
  WatchSettings s = Window();
  s.bound = 1.0;
  EXPECT_TRUE(Contains(message_of(s), "bound must be in (0, 1)"));
  s = Window();
  s.bound_share = 1.0;
  EXPECT_TRUE(Contains(message_of(s), "bound_share"));
  s = Window();
  s.worsen_factor = 1.0;
  EXPECT_TRUE(Contains(message_of(s), "worsen_factor"));
  s = Window();
  s.worsen_windows = 0;
  EXPECT_TRUE(Contains(message_of(s), "worsen_windows"));
  s = Window();
  s.training_rise_factor = std::nan("");
  EXPECT_TRUE(Contains(message_of(s), "training_rise_factor"));
  s = Window();
  s.cv_scale = Eigen::Vector3d(1, 1, 1);
  EXPECT_TRUE(Contains(message_of(s), "LearningWatch: cv_scale has 3 entries"));
  EXPECT_TRUE(Contains(message_of(Window(), 0), "num_mvs and num_cvs"));
}

TEST(LearningWatchTest, DisabledItNeverWarns) {
  WatchSettings settings = Window();
  settings.enabled = false;
  LearningWatch watch(2, 2, settings);
  Driver drive;
  drive.Feed(&watch, 3 * kWindow, 3 * kWindow);
  EXPECT_EQ(watch.warnings(), 0u);
  EXPECT_EQ(watch.windows(), 0);
}

TEST(LearningWatchTest, ObserveAllocatesNothing) {
  if (!MallocCounter::supported()) GTEST_SKIP() << "no allocation hook under this sanitizer";
  LearningWatch watch(2, 2, Window());
  Driver drive;
  MallocCounter counter;
  drive.Feed(&watch, kWindow, kWindow);  // raised
  drive.tracking.setConstant(3.0);
  drive.Feed(&watch, 2 * kWindow);  // cleared, raised
  drive.Feed(&watch, kWindow, 0, false);
  watch.Restart();
  drive.Feed(&watch, kWindow);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace neurodmc::learner
