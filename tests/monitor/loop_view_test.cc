#include "tools/monitor/loop_view.h"

#include <gtest/gtest.h>

#include <deque>
#include <random>

#include "idl/learning_warnings.h"
#include "idl/wire_vector.h"
#include "tests/monitor/monitor_test_support.h"
#include "tools/metrics/cycle_accumulator.h"

namespace neurodmc::monitor {
namespace {

using testing::MakeControlAction;
using testing::MakeDisturbance;
using testing::MakeMeasurement;
using testing::MakeSetPoint;
using testing::MakeStatus;
using testing::SmallShape;

const std::string kLoop = "loop-a";

// Every topic of sample k, in the order a lockstep loop sends them.
void AddSample(LoopView& view, std::uint64_t k) {
  view.Add(MakeDisturbance(kLoop, k));
  view.Add(MakeMeasurement(kLoop, k));
  view.Add(MakeControlAction(kLoop, k));
  view.Add(MakeStatus(kLoop, k));
}

TEST(LoopViewTest, IsePerCycleMatchesAHandComputation) {
  LoopView view(SmallShape(4));  // T = 3, 4 samples a cycle
  for (std::uint64_t k = 0; k < 8; ++k) {
    neurodmc::Measurement m = MakeMeasurement(kLoop, k);
    m.values({0.5 * static_cast<double>(k), -0.25 * static_cast<double>(k)});
    neurodmc::ControllerStatus s = MakeStatus(kLoop, k);
    s.setpoint({1.0, 0.0});
    s.delta_u_disturbance({0.5, 0.0});
    view.Add(MakeDisturbance(kLoop, k));
    view.Add(m);
    view.Add(MakeControlAction(kLoop, k));
    view.Add(s);
  }
  // Cycle 1: T·Σ(1 − k/2)² = 3·(1 + 0.25 + 0 + 0.25) and T·Σ(k/4)² = 3·(0 + 1 + 4 + 9)/16.
  // Cycle 2: 3·(1 + 2.25 + 4 + 6.25) and 3·(16 + 25 + 36 + 49)/16. All exact in binary.
  ASSERT_EQ(view.cycles().size(), 2u);
  EXPECT_EQ(view.cycles()[0].cycle, 1u);
  EXPECT_EQ(view.cycles()[0].first_sequence, 0u);
  EXPECT_EQ(view.cycles()[0].stats.ise(0), 4.5);
  EXPECT_EQ(view.cycles()[0].stats.ise(1), 2.625);
  EXPECT_EQ(view.cycles()[1].cycle, 2u);
  EXPECT_EQ(view.cycles()[1].first_sequence, 4u);
  EXPECT_EQ(view.cycles()[1].stats.ise(0), 40.5);
  EXPECT_EQ(view.cycles()[1].stats.ise(1), 23.625);
  EXPECT_EQ(view.cycles()[1].stats.dud_rms(0), 0.5);
  EXPECT_EQ(view.cycles()[1].stats.dud_rms(1), 0.0);
  EXPECT_EQ(view.pending(), 0u);  // lockstep order: each sample is joined once complete
  EXPECT_EQ(view.counters().joined, 8u);
  EXPECT_EQ(view.counters().in_ise, 8u);
}

// The topics of a loop come from different writers: each in order, interleaved anyhow.
TEST(LoopViewTest, IsBitIdenticalToCycleAccumulatorWhateverTheInterleaving) {
  const int n = 5, cycles = 6;
  std::mt19937 rng(12345);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<neurodmc::Measurement> measurements;
  std::vector<neurodmc::ControllerStatus> statuses;
  for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(n * cycles); ++k) {
    neurodmc::Measurement m = MakeMeasurement(kLoop, k);
    m.values({normal(rng), normal(rng) * 1e-3});
    neurodmc::ControllerStatus s = MakeStatus(kLoop, k);
    s.setpoint({normal(rng), 1.0 / 3.0});
    s.delta_u_disturbance({normal(rng) * 0.1, normal(rng)});
    measurements.push_back(m);
    statuses.push_back(s);
  }
  metrics::CycleAccumulator reference(2, 2, SmallShape().sample_time);
  std::vector<metrics::CycleStats> expected;
  for (int c = 0; c < cycles; ++c) {
    reference.Reset();
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(c * n + i);
      reference.Add(dds::FromWire(measurements[k].values()), dds::FromWire(statuses[k].setpoint()),
                    dds::FromWire(statuses[k].delta_u_disturbance()));
    }
    expected.push_back(reference.Stats());
  }

  for (unsigned seed = 0; seed < 20; ++seed) {
    LoopView view(SmallShape(n));
    std::mt19937 order(seed);
    std::deque<std::uint64_t> queues[4];
    for (std::uint64_t k = 0; k < measurements.size(); ++k) {
      for (auto& q : queues) q.push_back(k);
    }
    while (!queues[0].empty() || !queues[1].empty() || !queues[2].empty() || !queues[3].empty()) {
      auto& q = queues[order() % 4];
      if (q.empty()) continue;
      const std::uint64_t k = q.front();
      q.pop_front();
      if (&q == &queues[0]) view.Add(measurements[k]);
      if (&q == &queues[1]) view.Add(statuses[k]);
      if (&q == &queues[2]) view.Add(MakeControlAction(kLoop, k));
      if (&q == &queues[3]) view.Add(MakeDisturbance(kLoop, k));
    }
    ASSERT_EQ(view.cycles().size(), static_cast<std::size_t>(cycles)) << "seed " << seed;
    for (int c = 0; c < cycles; ++c) {
      const auto& got = view.cycles()[static_cast<std::size_t>(c)].stats;
      for (int i = 0; i < 2; ++i) {
        EXPECT_EQ(got.ise(i), expected[static_cast<std::size_t>(c)].ise(i))  // exact
            << "seed " << seed << " cycle " << c + 1 << " CV " << i;
        EXPECT_EQ(got.dud_rms(i), expected[static_cast<std::size_t>(c)].dud_rms(i));
      }
    }
  }
}

TEST(LoopViewTest, ReportsOnlyCompleteCycles) {
  LoopView view(SmallShape(4));
  // A monitor that joined late: samples 2, 3 of cycle 1, then cycles 2 and 3, where the
  // status of sample 9 never came.
  for (std::uint64_t k = 2; k < 12; ++k) {
    if (k == 9) {
      view.Add(MakeDisturbance(kLoop, k));
      view.Add(MakeMeasurement(kLoop, k));
      view.Add(MakeControlAction(kLoop, k));
      continue;
    }
    AddSample(view, k);
  }
  view.Finish();
  ASSERT_EQ(view.cycles().size(), 1u);
  EXPECT_EQ(view.cycles()[0].cycle, 2u);
  EXPECT_EQ(view.counters().joined, 10u);
  EXPECT_EQ(view.counters().in_ise, 9u);
}

TEST(LoopViewTest, WaitsForTheAcceptedStatusAndTheValidMeasurement) {
  std::vector<JoinedSample> joined;
  LoopView view(SmallShape(1), [&](const JoinedSample& s) { joined.push_back(s); });
  // A NaN measurement and its rejection come first; the good measurement, accepted, later.
  neurodmc::Measurement bad = MakeMeasurement(kLoop, 0);
  bad.values({std::nan(""), 0.0});
  neurodmc::ControllerStatus rejected = MakeStatus(kLoop, 0, false);
  rejected.setpoint({100.0, 100.0});
  view.Add(MakeDisturbance(kLoop, 0));
  view.Add(bad);
  view.Add(MakeControlAction(kLoop, 0));
  view.Add(rejected);
  EXPECT_EQ(view.pending(), 1u);
  EXPECT_TRUE(view.cycles().empty());
  view.Add(MakeMeasurement(kLoop, 0));
  view.Add(MakeStatus(kLoop, 0));
  ASSERT_EQ(joined.size(), 1u);
  EXPECT_TRUE(joined[0].accepted);
  EXPECT_TRUE(joined[0].in_ise);
  EXPECT_EQ(joined[0].r(0), testing::SetPointAt(0)[0]);
  ASSERT_EQ(view.cycles().size(), 1u);
  const double e0 = testing::SetPointAt(0)[0] - testing::Awkward(0, 0);
  const double e1 = testing::SetPointAt(0)[1] - testing::Awkward(0, 1);
  EXPECT_EQ(view.cycles()[0].stats.ise(0), 3.0 * (e0 * e0));
  EXPECT_EQ(view.cycles()[0].stats.ise(1), 3.0 * (e1 * e1));
  EXPECT_EQ(view.counters().invalid_measurements, 1u);
  EXPECT_EQ(view.counters().not_accepted, 1u);
  // A duplicate after the join is stale.
  view.Add(MakeMeasurement(kLoop, 0));
  EXPECT_EQ(view.counters().stale, 1u);
  EXPECT_EQ(view.pending(), 0u);
}

TEST(LoopViewTest, ASampleIsFinalOnceEveryTopicHasMovedPastIt) {
  std::vector<JoinedSample> joined;
  LoopView view(SmallShape(4), [&](const JoinedSample& s) { joined.push_back(s); });
  // Sample 0's action never comes; sample 1's does, so sample 0 is final without it.
  view.Add(MakeDisturbance(kLoop, 0));
  view.Add(MakeMeasurement(kLoop, 0));
  view.Add(MakeStatus(kLoop, 0));
  EXPECT_TRUE(joined.empty());
  EXPECT_FALSE(view.JoinedThrough(0));
  AddSample(view, 1);
  ASSERT_EQ(joined.size(), 2u);
  EXPECT_TRUE(view.JoinedThrough(1));
  EXPECT_EQ(joined[0].u.size(), 0);  // empty: it never came
  EXPECT_TRUE(joined[0].in_ise);     // the ISE needs only y and the status
  EXPECT_EQ(joined[1].u.size(), 2);
  EXPECT_EQ(joined[1].u_network(0), 1.0 / 7.0);
  EXPECT_EQ(joined[1].d(0), -0.25);
  EXPECT_EQ(joined[1].sample_time, 3.0);
}

TEST(LoopViewTest, WithoutAControllerThePendingSamplesStayBounded) {
  std::vector<JoinedSample> joined;
  LoopView view(SmallShape(4), [&](const JoinedSample& s) { joined.push_back(s); });
  view.Add(MakeSetPoint(kLoop, 0.0, 0.25, -0.5));
  const std::uint64_t total = LoopView::kMaxPending + 10;
  for (std::uint64_t k = 0; k < total; ++k) {
    view.Add(MakeMeasurement(kLoop, k));
    view.Add(MakeDisturbance(kLoop, k));
  }
  EXPECT_EQ(view.pending(), LoopView::kMaxPending);
  EXPECT_EQ(joined.size(), 10u);
  view.Finish();
  EXPECT_EQ(view.pending(), 0u);
  EXPECT_EQ(joined.size(), total);
  EXPECT_TRUE(view.cycles().empty());
  // Without a status, the set point is the SetPoint topic's.
  ASSERT_EQ(joined[0].r.size(), 2);
  EXPECT_EQ(joined[0].r(1), -0.5);
  EXPECT_FALSE(joined[0].has_status);
}

TEST(LoopViewTest, SumsTheControllersCountersOverItsRestarts) {
  LoopView view(SmallShape(4));
  auto status = [&](std::uint64_t k, std::uint64_t rejected, std::uint64_t late) {
    neurodmc::ControllerStatus s = MakeStatus(kLoop, k);
    s.rejected(rejected);
    s.late(late);
    view.Add(s);
  };
  status(0, 1, 0);
  status(1, 3, 2);
  status(2, 0, 0);  // restarted
  status(3, 2, 1);
  EXPECT_EQ(view.counters().rejected, 5u);
  EXPECT_EQ(view.counters().late, 3u);
  EXPECT_EQ(view.counters().statuses, 4u);
}

TEST(LoopViewTest, LatestValuesFollowEachTopic) {
  LoopView view(SmallShape(4));
  view.Add(MakeSetPoint(kLoop, 0.0, 0.25, -0.5));
  EXPECT_EQ(view.latest().r(0), 0.25);
  AddSample(view, 0);
  AddSample(view, 1);
  const LatestValues& v = view.latest();
  ASSERT_TRUE(v.sequence_number.has_value());
  EXPECT_EQ(*v.sequence_number, 1u);
  EXPECT_EQ(v.y(0), testing::Awkward(1, 0));
  EXPECT_EQ(v.r, dds::FromWire(testing::SetPointAt(1)));
  EXPECT_EQ(v.u_dmc(0), 0.1);
  EXPECT_EQ(v.delta_u_disturbance, dds::FromWire(testing::DeltaUdAt(1)));
  EXPECT_TRUE(v.learning);
}

// The learning watch's warnings: counted once per joined sample (a repeated status is not a
// new sample), the MVs at their bound remembered, the latest shown as it came.
TEST(LoopViewTest, CountsTheLearningWarningsOncePerJoinedSample) {
  LoopView view(SmallShape(4));
  for (std::uint64_t k = 0; k < 8; ++k) {
    view.Add(MakeDisturbance(kLoop, k));
    view.Add(MakeMeasurement(kLoop, k));
    view.Add(MakeControlAction(kLoop, k));
    neurodmc::ControllerStatus s = MakeStatus(kLoop, k);
    s.network_output_scale({0.5, 0.3});
    s.network_input_scale({0.25});
    s.network_output_at_bound({false, k >= 2 && k < 6});
    s.learning_warnings((k >= 2 && k < 6 ? dds::kOutputAtBoundWarning : 0u) |
                        (k == 7 ? dds::kLearningWorsensWarning : 0u));
    view.Add(s);
    if (k == 3) view.Add(s);  // a repeat
  }
  view.Finish();
  EXPECT_EQ(view.counters().warning_samples[0], 4u);  // output_at_bound: samples 2 to 5
  EXPECT_EQ(view.counters().warning_samples[1], 1u);  // learning_worsens: sample 7
  EXPECT_EQ(view.counters().output_at_bound_mvs, (std::vector<bool>{false, true}));
  const LatestValues& v = view.latest();
  EXPECT_EQ(v.learning_warnings, dds::kLearningWorsensWarning);
  EXPECT_EQ(v.network_output_at_bound, (std::vector<bool>{false, false}));
  EXPECT_EQ(v.network_output_scale, Eigen::Vector2d(0.5, 0.3));
  EXPECT_EQ(v.network_input_scale, Eigen::VectorXd::Constant(1, 0.25));
}

TEST(LoopViewTest, RepeatsAndStragglersAreNotNewSamples) {
  LoopView view(SmallShape(4));
  for (std::uint64_t k : {0, 1, 1, 2, 0, 3}) view.Add(MakeMeasurement(kLoop, k));
  EXPECT_EQ(view.counters().measurements, 6u);
  EXPECT_EQ(view.counters().samples, 4u);
}

TEST(LoopViewTest, RefusesABadShape) {
  LoopShape shape = SmallShape(4);
  shape.cycle_samples = 0;
  EXPECT_THROW(LoopView{shape}, std::invalid_argument);
  shape = SmallShape(4);
  shape.sample_time = 0.0;
  EXPECT_THROW(LoopView{shape}, std::invalid_argument);
}

}  // namespace
}  // namespace neurodmc::monitor
