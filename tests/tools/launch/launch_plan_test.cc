#include "tools/launch/launch_plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace neurodmc::launch {
namespace {

namespace fs = std::filesystem;
using Argv = std::vector<std::string>;

// Like Wood-Berry: 1-min samples, 300 to a cycle, 5 cycles.
config::Scenario SmallScenario() {
  config::Scenario scenario;
  scenario.plant.name = "column";
  scenario.plant.sample_time = 1.0;
  scenario.plant.time_unit = "min";
  scenario.training.cycle_duration = 300.0;
  scenario.training.cycles = 5;
  return scenario;
}

LaunchOptions Options() {
  LaunchOptions options;
  options.scenario = "/scenarios/column.yaml";
  options.out = "/results/run";
  options.loop_id = "north";
  options.domain = 17;
  return options;
}

TEST(LaunchPlanTest, GivesEachProcessTheLoopAndItsOwnPart) {
  LaunchOptions options = Options();
  options.lockstep = true;
  const LaunchPlan plan = MakeLaunchPlan(options, SmallScenario(), "/opt/bin", 1234);
  const Argv common{"--domain", "17", "--loop-id", "north", "--config", "/scenarios/column.yaml"};
  auto with = [&](const std::string& binary, const Argv& extra) {
    Argv argv{"/opt/bin/" + binary};
    argv.insert(argv.end(), common.begin(), common.end());
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  };
  EXPECT_EQ(plan.monitor,
            with("neurodmc-monitor",
                 {"--db", "/results/run/log.sqlite", "--out", "/results/run/plots", "--samples",
                  "1500", "--cycle-samples", "300", "--ready-file", "/results/run/monitor.ready"}));
  EXPECT_EQ(plan.controller, with("neurodmc-controller", {"--kind", "neural", "--checkpoint",
                                                          "/results/run/weights.txt"}));
  EXPECT_EQ(plan.plant, with("neurodmc-plant", {"--cycles", "5", "--pattern", "training",
                                                "--wait-readers", "2", "--lockstep"}));
  EXPECT_EQ(plan.samples, 1500);
  EXPECT_EQ(plan.controller_log, "/results/run/controller.log");
  EXPECT_EQ(plan.plant_log, "/results/run/plant.log");
  EXPECT_EQ(plan.loop_id, "north");
  EXPECT_DOUBLE_EQ(plan.run_seconds, 60.0 + 1500 * 0.01 * 2);  // lockstep: 10 ms a sample
}

TEST(LaunchPlanTest, RealTimePacesThePlantAndBoundsTheRunByItsLength) {
  LaunchOptions options = Options();
  options.time_scale = 600.0;  // a 1-min sample every 0.1 s
  options.cycles = 2;
  options.kind = "dmc";
  options.pattern = "random";
  options.weights = "/w/start.txt";
  const LaunchPlan plan = MakeLaunchPlan(options, SmallScenario(), "/opt/bin", 1234);
  EXPECT_EQ(plan.samples, 600);
  ASSERT_EQ(plan.plant.size(), 15u);
  ASSERT_EQ(plan.controller.size(), 13u);
  const Argv plant_own(plan.plant.end() - 8, plan.plant.end());
  EXPECT_EQ(plant_own, (Argv{"--cycles", "2", "--pattern", "random", "--wait-readers", "2",
                             "--time-scale", std::to_string(600.0)}));
  const Argv controller_own(plan.controller.end() - 6, plan.controller.end());
  EXPECT_EQ(controller_own, (Argv{"--kind", "dmc", "--checkpoint", "/results/run/weights.txt",
                                  "--weights", "/w/start.txt"}));
  EXPECT_DOUBLE_EQ(plan.run_seconds, 60.0 + 600 * 0.1 * 2);
  EXPECT_EQ(std::count(plan.monitor.begin(), plan.monitor.end(), "--dmc-alone-summary"), 0);
  options.dmc_alone_summary = "/dmc/plots/summary.json";  // passed on to the monitor
  const LaunchPlan with_reference = MakeLaunchPlan(options, SmallScenario(), "/opt/bin", 1234);
  const Argv monitor_own(with_reference.monitor.end() - 2, with_reference.monitor.end());
  EXPECT_EQ(monitor_own, (Argv{"--dmc-alone-summary", "/dmc/plots/summary.json"}));
  options.timeout = 7.5;
  EXPECT_EQ(MakeLaunchPlan(options, SmallScenario(), "/opt/bin", 1234).run_seconds, 7.5);
}

TEST(LaunchPlanTest, TheDomainFollowsFromThePidUnlessGiven) {
  LaunchOptions options = Options();
  options.domain = -1;
  EXPECT_EQ(MakeLaunchPlan(options, SmallScenario(), "/b", 460).domain, 1);
  EXPECT_EQ(MakeLaunchPlan(options, SmallScenario(), "/b", 461).domain, 2);
  EXPECT_EQ(MakeLaunchPlan(options, SmallScenario(), "/b", 229).domain, 230);
  options.domain = 0;
  EXPECT_EQ(MakeLaunchPlan(options, SmallScenario(), "/b", 461).domain, 0);
}

TEST(LaunchPlanTest, RelativePathsBecomeAbsolute) {
  LaunchOptions options = Options();
  options.scenario = "column.yaml";
  options.out = "out/launch";
  const LaunchPlan plan = MakeLaunchPlan(options, SmallScenario(), "/b", 1);
  EXPECT_EQ(plan.out, (fs::current_path() / "out/launch").string());
  EXPECT_EQ(plan.monitor[6], (fs::current_path() / "column.yaml").string());
  EXPECT_EQ(plan.weights, (fs::current_path() / "out/launch/weights.txt").string());
}

TEST(LaunchPlanTest, SaysWhatItRunsAndWhereTheResultsAre) {
  LaunchOptions options = Options();
  options.lockstep = true;
  EXPECT_EQ(Headline(MakeLaunchPlan(options, SmallScenario(), "/b", 1)),
            "neurodmc-launch: column, 5 cycles of 300 samples, lockstep, domain 17, results in "
            "/results/run");
  options.lockstep = false;
  const LaunchPlan plan = MakeLaunchPlan(options, SmallScenario(), "/b", 1);
  EXPECT_EQ(Headline(plan),
            "neurodmc-launch: column, 5 cycles of 300 samples, real time ×36000, domain 17, "
            "results in /results/run");
  EXPECT_EQ(ResultsText(plan),
            "\nlog:      /results/run/log.sqlite\nplots:    /results/run/plots/*.png\n"
            "weights:  /results/run/weights.txt\nprocesses: /results/run/{plant,controller}.log\n");
}

TEST(LaunchPlanTest, SecuredGivesEachProcessItsOwnIdentityInAThrowawayKeystore) {
  LaunchOptions options = Options();
  options.secure = true;
  const LaunchPlan plan = MakeLaunchPlan(options, SmallScenario(), "/opt/bin", 1234);
  EXPECT_EQ(plan.keystore, "/results/run/keystore");
  auto security_of = [](const Argv& argv) {
    for (std::size_t i = 0; i + 1 < argv.size(); ++i) {
      if (argv[i] == "--security") return argv[i + 1];
    }
    return std::string("(none)");
  };
  EXPECT_EQ(security_of(plan.plant), "/results/run/keystore/plant");
  EXPECT_EQ(security_of(plan.controller), "/results/run/keystore/controller");
  EXPECT_EQ(security_of(plan.monitor), "/results/run/keystore/monitor");
  EXPECT_NE(Headline(plan).find("secured"), std::string::npos) << Headline(plan);

  const LaunchPlan open = MakeLaunchPlan(Options(), SmallScenario(), "/opt/bin", 1234);
  EXPECT_TRUE(open.keystore.empty());
  EXPECT_EQ(security_of(open.plant), "(none)");
  EXPECT_EQ(security_of(open.monitor), "(none)");
}

TEST(LaunchPlanTest, WithHttpTheMonitorServesThePageAndIsAnOperatorUnderSecurity) {
  LaunchOptions options = Options();
  EXPECT_EQ(MakeLaunchPlan(options, SmallScenario(), "/opt/bin", 1234).monitor_role, "monitor");
  options.http = "8080";
  options.secure = true;
  const LaunchPlan plan = MakeLaunchPlan(options, SmallScenario(), "/opt/bin", 1234);
  const auto http = std::find(plan.monitor.begin(), plan.monitor.end(), "--http");
  ASSERT_NE(http, plan.monitor.end());
  EXPECT_EQ(Argv(http, http + 4),
            (Argv{"--http", "8080", "--http-info", "/results/run/http.json"}));
  EXPECT_EQ(plan.monitor_role, "operator");  // the page's set points and commands are writes
}

}  // namespace
}  // namespace neurodmc::launch
