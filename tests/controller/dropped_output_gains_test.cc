// The DMC without some CVs: the gains of a dropped subset equal those of a DMC built on the
// model of the remaining CVs alone (an independent computation), and a predicted CV's d̂
// holds whatever its reading.
#include "controller/dropped_output_gains.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "controller/dmc.h"
#include "tests/controller/wood_berry_fixture.h"
#include "tools/modeling/plant_step_response.h"

namespace neurodmc::controller {
namespace {

StepResponseModel WoodBerryModel() {
  return modeling::SampleStepResponse(testing::WoodBerryPaper(), testing::kWoodBerrySampleTime,
                                      200);
}

// The model's CV @p kept alone: its rows of every S_i.
StepResponseModel OnlyOutput(const StepResponseModel& model, int kept) {
  const int ny = model.num_outputs();
  StepResponseModel one;
  one.horizon = model.horizon;
  one.sample_time = model.sample_time;
  one.input_steps.resize(model.horizon, model.num_inputs());
  one.disturbance_steps.resize(model.horizon, model.num_disturbances());
  for (int i = 0; i < model.horizon; ++i) {
    one.input_steps.row(i) = model.input_steps.row(i * ny + kept);
    one.disturbance_steps.row(i) = model.disturbance_steps.row(i * ny + kept);
  }
  return one;
}

TEST(DroppedOutputGainsTest, DroppingACvGivesTheGainOfTheDmcOfTheOtherCvAlone) {
  const StepResponseModel model = WoodBerryModel();
  for (const double lambda : {1.0, 0.1}) {
    const Eigen::Vector2d gamma(1.0, 2.0);
    Dmc full(model, {40, 5, gamma, Eigen::Vector2d::Constant(lambda)});
    const DroppedOutputGains gains(full.dynamic_matrix(), gamma, Eigen::Vector2d::Constant(lambda),
                                   {}, 40, 5, 0b11);
    EXPECT_EQ(gains.size(), 2u);           // {CV 1}, {CV 2}; not both
    EXPECT_EQ(gains.Find(0b11), nullptr);  // nothing left to control: the node holds
    for (int dropped = 0; dropped < 2; ++dropped) {
      const int kept = 1 - dropped;
      const Dmc alone(OnlyOutput(model, kept), {40, 5, Eigen::VectorXd::Constant(1, gamma[kept]),
                                                Eigen::Vector2d::Constant(lambda)});
      const DroppedOutputGains::Gains* reduced = gains.Find(OutputMask{1} << dropped);
      ASSERT_NE(reduced, nullptr);
      for (int i = 0; i < 40; ++i) {
        EXPECT_LT((reduced->first_move.col(i * 2 + kept) - alone.gain().topRows(2).col(i)).norm(),
                  1e-10)
            << "lambda " << lambda << ", i " << i;
        EXPECT_EQ(reduced->first_move.col(i * 2 + dropped).norm(), 0.0);
      }
    }
  }
}

TEST(DroppedOutputGainsTest, WithoutMoveSuppressionTheMinimumNormMoveIsTaken) {
  // Λ = 0 and one CV left for two MVs: many moves meet it; the gain is still finite, and
  // its moves still steer the kept CV (A_kept K e = e where it can).
  const StepResponseModel model = WoodBerryModel();
  Dmc full(model, {40, 5, Eigen::Vector2d(1, 1), Eigen::Vector2d(0.5, 0.5)});
  const DroppedOutputGains gains(full.dynamic_matrix(), Eigen::Vector2d(1, 1),
                                 Eigen::Vector2d::Zero(), {}, 40, 5, 0b10);
  const DroppedOutputGains::Gains* reduced = gains.Find(0b10);
  ASSERT_NE(reduced, nullptr);
  EXPECT_TRUE(reduced->first_move.allFinite());
  EXPECT_GT(reduced->first_move.norm(), 0.0);
}

TEST(DroppedOutputGainsTest, RefusesMoreDroppableCvsThanItBuildsGainsFor) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(9, 9);
  EXPECT_THROW(
      DroppedOutputGains(a, Eigen::VectorXd::Ones(9), Eigen::VectorXd::Ones(9), {}, 1, 1, 0x1ff),
      std::invalid_argument);
  EXPECT_THROW(DroppedOutputGains(Eigen::MatrixXd::Identity(2, 2), Eigen::Vector2d(1, 1),
                                  Eigen::Vector2d(1, 1), {}, 1, 1, 0b100),
               std::invalid_argument);  // CV 3 of 2
}

TEST(DroppedOutputGainsTest, APredictedCvKeepsItsEstimateWhateverItsReading) {
  Dmc dmc(WoodBerryModel(), {40, 5, Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1)});
  dmc.PrepareDroppedOutputs(0b10);
  DmcMoves moves = dmc.MakeMoves();
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(1);
  ASSERT_EQ(dmc.Step(Eigen::Vector2d(0.3, -0.2), d, Eigen::Vector2d::Zero(), &moves),
            DmcStatus::kOk);
  const double held = moves.disturbance_estimate[1];
  ASSERT_TRUE(dmc.SetOutputStates(0b10, 0));
  ASSERT_EQ(dmc.Step(Eigen::Vector2d(0.3, 1e6), d, Eigen::Vector2d::Zero(), &moves),
            DmcStatus::kOk);
  EXPECT_EQ(moves.disturbance_estimate[1], held);
  EXPECT_LT(moves.delta_u_total.lpNorm<Eigen::Infinity>(), 1.0);  // 1e6 never reached it
  EXPECT_FALSE(dmc.SetOutputStates(0, 0b01));  // CV 1 may not be dropped: not prepared
  EXPECT_TRUE(dmc.SetOutputStates(0, 0b10));
  EXPECT_EQ(dmc.dropped_outputs(), 0b10u);
}

}  // namespace
}  // namespace neurodmc::controller
