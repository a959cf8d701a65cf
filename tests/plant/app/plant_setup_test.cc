#include "plant/app/plant_setup.h"

#include <gtest/gtest.h>

#include "tools/config/config_node.h"

namespace neurodmc::plant {
namespace {

PlantRunOptions WoodBerry() {
  PlantRunOptions options;
  options.common.config = std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/wood_berry.yaml";
  return options;
}

TEST(PlantSetupTest, ReadsTheScenariosPlantScheduleAndPace) {
  PlantRunOptions options = WoodBerry();
  options.cycles = 3;
  options.time_scale = 600.0;
  const PlantSetup setup = LoadPlantSetup(options);
  EXPECT_EQ(setup.plant_file.name, "wood-berry-paper");
  EXPECT_EQ(setup.cycles, 3);
  EXPECT_EQ(setup.schedule->cycle_samples(), 300);  // 900-min cycles of 3-min samples
  EXPECT_EQ(setup.run.samples, 900);
  EXPECT_EQ(setup.run.substeps, 1);
  EXPECT_DOUBLE_EQ(setup.run.tick_seconds, 3.0 * 60.0 / 600.0);
  EXPECT_DOUBLE_EQ(setup.plant->sample_time(), 3.0);
  EXPECT_DOUBLE_EQ(setup.steady.outputs[0], 96.25);
  EXPECT_DOUBLE_EQ(setup.steady.inputs[1], 1.71);
}

TEST(PlantSetupTest, SubstepsShortenTheSimulatorsSampleAndNeedRealTime) {
  PlantRunOptions options = WoodBerry();
  options.samples = 10;
  const PlantSetup setup = LoadPlantSetup(options, 10);
  EXPECT_EQ(setup.run.samples, 10);
  EXPECT_EQ(setup.run.substeps, 10);
  EXPECT_DOUBLE_EQ(setup.plant->sample_time(), 0.3);
  EXPECT_DOUBLE_EQ(setup.run.tick_seconds, 0.3 * 60.0 / options.time_scale);
  options.lockstep = true;
  EXPECT_THROW(LoadPlantSetup(options, 10), config::ConfigError);
}

TEST(PlantSetupTest, AnotherPlantFileReplacesTheScenariosPlant) {
  PlantRunOptions options = WoodBerry();
  options.plant_file = std::string(NEURODMC_SOURCE_DIR) + "/plant/models/wood_berry_1973.yaml";
  EXPECT_EQ(LoadPlantSetup(options).plant_file.name, "wood-berry-1973");
  options.pattern = "zigzag";
  EXPECT_THROW(LoadPlantSetup(options), config::ConfigError);
}

}  // namespace
}  // namespace neurodmc::plant
