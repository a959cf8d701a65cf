#include "tools/monitor/live_setup.h"

#include <gtest/gtest.h>

#include "tests/support/column_scenario.h"

namespace neurodmc::monitor {
namespace {

// Wood-Berry's shape: two CVs, two MVs, one disturbance, 1-min samples, 300 to a cycle.
config::PlantScenario Column() {
  auto scenario = neurodmc::testing::ColumnScenario<config::PlantScenario>();
  scenario.training.cycle_duration = 300.0;
  return scenario;
}

TEST(LiveSetupTest, TakesTheShapeAndTheNamesFromTheScenario) {
  const LiveSetup setup = MakeLiveSetup(Column(), {7, "north", false, 0, "", "", "wb.yaml"});
  const LogMeta& meta = setup.meta;
  EXPECT_EQ(meta.shape.num_outputs, 2);
  EXPECT_EQ(meta.shape.num_inputs, 2);
  EXPECT_EQ(meta.shape.num_disturbances, 1);
  EXPECT_EQ(meta.shape.sample_time, 1.0);
  EXPECT_EQ(meta.shape.cycle_samples, 300);
  EXPECT_NO_THROW(meta.shape.Check());
  EXPECT_EQ(meta.names.outputs, (std::vector<std::string>{"x_d", "x_b"}));
  EXPECT_EQ(meta.names.inputs, (std::vector<std::string>{"R", "S"}));
  EXPECT_EQ(meta.names.disturbances, (std::vector<std::string>{"F"}));
  // The plant file's units, for the plots' axes.
  EXPECT_EQ(meta.units.outputs, (std::vector<std::string>{"mol%", "mol%"}));
  EXPECT_EQ(meta.units.inputs, (std::vector<std::string>{"lb/min", "lb/min"}));
  EXPECT_EQ(meta.units.disturbances, (std::vector<std::string>{"lb/min"}));
  EXPECT_EQ(meta.domain, 7);
  EXPECT_EQ(meta.loop_id, "north");
  EXPECT_FALSE(meta.all_loops);
  EXPECT_EQ(meta.time_unit, "min");
  EXPECT_EQ(meta.config, "wb.yaml");
  EXPECT_FALSE(meta.started_at.empty());
  EXPECT_EQ(setup.db, "out/monitor/north.sqlite");
  EXPECT_EQ(setup.out, "out/monitor/north");
}

TEST(LiveSetupTest, CycleSamplesOverrideTheScenario) {
  EXPECT_EQ(MakeLiveSetup(Column(), {0, "a", false, 12, "", "", ""}).meta.shape.cycle_samples, 12);
  config::PlantScenario fast = Column();
  fast.plant.sample_time = 3.0;
  EXPECT_EQ(MakeLiveSetup(fast, {0, "a", false, 0, "", "", ""}).meta.shape.cycle_samples, 100);
}

TEST(LiveSetupTest, AllLoopsRecordsUnderItsOwnNameWithoutALoopId) {
  const LiveSetup setup = MakeLiveSetup(Column(), {0, "loop1", true, 0, "", "", ""});
  EXPECT_TRUE(setup.meta.all_loops);
  EXPECT_EQ(setup.meta.loop_id, "");
  EXPECT_EQ(setup.db, "out/monitor/all-loops.sqlite");
  EXPECT_EQ(setup.out, "out/monitor/all-loops");
}

TEST(LiveSetupTest, GivenPathsWinAndALoopIdBecomesASafeFileName) {
  EXPECT_EQ(MakeLiveSetup(Column(), {0, "plant 3/a", false, 0, "", "", ""}).db,
            "out/monitor/plant_3_a.sqlite");
  const LiveSetup given = MakeLiveSetup(Column(), {0, "a", false, 0, "/x/log.db", "", ""});
  EXPECT_EQ(given.db, "/x/log.db");
  EXPECT_EQ(given.out, "/x/log");
  EXPECT_EQ(MakeLiveSetup(Column(), {0, "a", false, 0, "/x/log.db", "/y", ""}).out, "/y");
}

TEST(LiveSetupTest, TheExportFolderIsTheLogWithoutItsExtension) {
  EXPECT_EQ(DefaultOutFor("out/monitor/loop1.sqlite"), "out/monitor/loop1");
  EXPECT_EQ(DefaultOutFor("log.db"), "log");
  EXPECT_EQ(DefaultOutFor("out/log"), "out/log.export");
}

}  // namespace
}  // namespace neurodmc::monitor
