#include "tools/plant_benchmark/random_plant.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <vector>

#include "tools/config/plant_file.h"

namespace neurodmc::plant_benchmark {
namespace {

constexpr int kSeeds = 300;

// Bit for bit: memcmp of the doubles, so that -0.0 against 0.0 or a NaN would show.
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(RandomPlantTest, TheSameSeedGivesTheSamePlantBitForBit) {
  for (const std::uint64_t seed : std::vector<std::uint64_t>{0, 1, 42, PlantSeed(1, 7)}) {
    const RandomPlant a = MakeRandomPlant(seed), b = MakeRandomPlant(seed);
    ASSERT_EQ(a.size, b.size);
    ASSERT_EQ(a.num_disturbances, b.num_disturbances);
    EXPECT_TRUE(SameBits(a.condition, b.condition));
    const plant::TransferFunctionMatrix &g = a.transfer_functions, &h = b.transfer_functions;
    for (int i = 0; i < g.num_outputs(); ++i) {
      for (int j = 0; j < g.num_columns(); ++j) {
        EXPECT_TRUE(SameBits(g.at(i, j).gain, h.at(i, j).gain));
        EXPECT_TRUE(SameBits(g.at(i, j).time_constant, h.at(i, j).time_constant));
        EXPECT_TRUE(SameBits(g.at(i, j).dead_time, h.at(i, j).dead_time));
      }
    }
    EXPECT_EQ(PlantFileYaml(a), PlantFileYaml(b));
  }
  EXPECT_NE(PlantFileYaml(MakeRandomPlant(1)), PlantFileYaml(MakeRandomPlant(2)));
}

TEST(RandomPlantTest, PlantSeedsDifferAcrossIndicesAndBases) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t base = 0; base < 20; ++base) {
    for (int index = 0; index < 50; ++index) seeds.insert(PlantSeed(base, index));
  }
  EXPECT_EQ(seeds.size(), 20u * 50u);
}

// The condition number of G(0), from an SVD of the plant's own gains (not the generator's
// U, σ, V), is the one drawn.
TEST(RandomPlantTest, ConditionNumberIsTheDrawnOneByAnIndependentSvd) {
  for (int s = 0; s < kSeeds; ++s) {
    const RandomPlant p = MakeRandomPlant(PlantSeed(3, s));
    Eigen::MatrixXd gains(p.size, p.size);
    for (int i = 0; i < p.size; ++i) {
      for (int j = 0; j < p.size; ++j) gains(i, j) = p.transfer_functions.at(i, j).gain;
    }
    const Eigen::BDCSVD<Eigen::MatrixXd> svd(gains);
    const Eigen::VectorXd& sigma = svd.singularValues();
    const double condition = sigma.maxCoeff() / sigma.minCoeff();
    EXPECT_NEAR(condition / p.condition, 1.0, 1e-9) << "seed " << p.seed;
    EXPECT_GE(p.condition, 1.0);
    EXPECT_LE(p.condition, 100.0);
  }
}

TEST(RandomPlantTest, SizesGainsAndDeadTimesKeepTheirRules) {
  const RandomPlantRanges r;
  std::set<int> sizes, disturbances;
  int faster_than_every_mv = 0, slower_than_every_mv = 0;
  double lowest_condition = 100.0, highest_condition = 1.0;
  for (int s = 0; s < kSeeds; ++s) {
    const RandomPlant p = MakeRandomPlant(PlantSeed(4, s));
    const plant::TransferFunctionMatrix& g = p.transfer_functions;
    sizes.insert(p.size);
    disturbances.insert(p.num_disturbances);
    lowest_condition = std::min(lowest_condition, p.condition);
    highest_condition = std::max(highest_condition, p.condition);
    ASSERT_EQ(g.num_outputs(), p.size);
    ASSERT_EQ(g.num_inputs(), p.size);
    ASSERT_EQ(g.num_disturbances(), p.num_disturbances);
    const double largest = p.steady_gain.cwiseAbs().maxCoeff();
    EXPECT_GE(largest, r.min_largest_gain * (1 - 1e-12));
    EXPECT_LE(largest, r.max_largest_gain * (1 + 1e-12));
    for (int i = 0; i < p.size; ++i) {
      double fastest_mv = 1e9, slowest_mv = 0.0;
      for (int j = 0; j < p.size; ++j) {
        const plant::FirstOrderDeadTime& e = g.at(i, j);
        EXPECT_EQ(e.gain, p.steady_gain(i, j));
        EXPECT_GE(e.time_constant, r.min_time_constant);
        EXPECT_LE(e.time_constant, r.max_time_constant);
        EXPECT_GE(e.dead_time, 0.0);
        EXPECT_LE(e.dead_time, r.max_input_dead_time);
        fastest_mv = std::min(fastest_mv, e.dead_time);
        slowest_mv = std::max(slowest_mv, e.dead_time);
      }
      for (int k = 0; k < p.num_disturbances; ++k) {
        const plant::FirstOrderDeadTime& e = g.at(i, p.size + k);
        EXPECT_EQ(e.gain, p.disturbance_steady_gain(i, k));
        EXPECT_GE(std::abs(e.gain), r.min_disturbance_gain_fraction * largest * (1 - 1e-12));
        EXPECT_LE(std::abs(e.gain), largest * (1 + 1e-12));
        EXPECT_GE(e.time_constant, r.min_time_constant);
        EXPECT_LE(e.time_constant, r.max_time_constant);
        EXPECT_GE(e.dead_time, 0.0);
        EXPECT_LE(e.dead_time, fastest_mv + r.max_extra_disturbance_dead_time);
        if (e.dead_time < fastest_mv) ++faster_than_every_mv;
        if (e.dead_time > slowest_mv) ++slower_than_every_mv;
      }
    }
  }
  EXPECT_EQ(sizes, (std::set<int>{2, 3, 4}));
  EXPECT_EQ(disturbances, (std::set<int>{1, 2, 3}));
  // Log-uniform over two decades: both ends are reached within a few percent.
  EXPECT_LT(lowest_condition, 1.1);
  EXPECT_GT(highest_condition, 90.0);
  // Both kinds occur: disturbances no MV can meet in time, and ones feedforward can meet.
  EXPECT_GT(faster_than_every_mv, 10);
  EXPECT_GT(slower_than_every_mv, 10);
}

// Stable by construction (τ > 0), and checked by simulation: after every step response has
// settled, a unit step of each input or disturbance leaves the outputs at that column's gains.
TEST(RandomPlantTest, EveryElementIsStableAndSettlesToItsGain) {
  for (int s = 0; s < 20; ++s) {
    const RandomPlant p = MakeRandomPlant(PlantSeed(5, s));
    const std::string path = ::testing::TempDir() + "stable_plant.yaml";
    std::ofstream(path) << PlantFileYaml(p);
    const config::PlantFile file = config::LoadPlantFile(path);
    const int settle = static_cast<int>(std::ceil(SlowestSettling(p, 20.0)));
    for (int column = 0; column < p.size + p.num_disturbances; ++column) {
      for (int i = 0; i < p.size; ++i) {
        EXPECT_GT(p.transfer_functions.at(i, column).time_constant, 0.0);
      }
      const auto simulator = config::MakePlant(file);
      Eigen::VectorXd u = Eigen::VectorXd::Zero(p.size),
                      d = Eigen::VectorXd::Zero(p.num_disturbances);
      if (column < p.size) {
        u(column) = 1.0;
      } else {
        d(column - p.size) = 1.0;
      }
      for (int k = 0; k < settle; ++k)
        ASSERT_EQ(simulator->Advance(u, d), plant::AdvanceStatus::kOk);
      for (int i = 0; i < p.size; ++i) {
        const double gain = column < p.size ? p.steady_gain(i, column)
                                            : p.disturbance_steady_gain(i, column - p.size);
        EXPECT_NEAR(simulator->output()(i), gain, 1e-7 * std::abs(gain) + 1e-12)
            << "seed " << p.seed << " output " << i << " column " << column;
      }
    }
  }
}

TEST(RandomPlantTest, ThePlantFileRoundTripsThroughLoadPlantFile) {
  for (int s = 0; s < 20; ++s) {
    const RandomPlant p = MakeRandomPlant(PlantSeed(6, s));
    const std::string path = ::testing::TempDir() + "round_trip_plant.yaml";
    std::ofstream(path) << PlantFileYaml(p);
    const config::PlantFile file = config::LoadPlantFile(path);
    EXPECT_EQ(file.name, p.name);
    EXPECT_EQ(file.type, "transfer_function_matrix");
    EXPECT_EQ(file.sample_time, p.sample_time);
    ASSERT_EQ(file.num_outputs(), p.size);
    ASSERT_EQ(file.num_inputs(), p.size);
    ASSERT_EQ(file.num_disturbances(), p.num_disturbances);
    const config::SteadyState steady = config::SteadyStateOf(file);
    EXPECT_EQ(steady.outputs, p.output_steady_state);
    EXPECT_EQ(steady.inputs, p.input_steady_state);
    EXPECT_EQ(steady.disturbances, p.disturbance_steady_state);
    ASSERT_TRUE(file.transfer_functions.has_value());
    for (int i = 0; i < p.size; ++i) {
      for (int j = 0; j < p.size + p.num_disturbances; ++j) {
        const plant::FirstOrderDeadTime &a = file.transfer_functions->at(i, j),
                                        &b = p.transfer_functions.at(i, j);
        EXPECT_TRUE(SameBits(a.gain, b.gain)) << i << "," << j;
        EXPECT_TRUE(SameBits(a.time_constant, b.time_constant)) << i << "," << j;
        EXPECT_TRUE(SameBits(a.dead_time, b.dead_time)) << i << "," << j;
      }
    }
  }
}

TEST(RandomPlantTest, EmptyRangesAreRefused) {
  RandomPlantRanges r;
  r.min_size = 3;
  r.max_size = 2;
  EXPECT_THROW(MakeRandomPlant(1, r), std::invalid_argument);
  r = {};
  r.max_condition = 0.5;
  EXPECT_THROW(MakeRandomPlant(1, r), std::invalid_argument);
  r = {};
  r.min_time_constant = 0.0;
  EXPECT_THROW(MakeRandomPlant(1, r), std::invalid_argument);
}

}  // namespace
}  // namespace neurodmc::plant_benchmark
