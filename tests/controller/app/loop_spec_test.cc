#include "controller/app/loop_spec.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tools/config/config_node.h"

namespace neurodmc::controller {
namespace {

TEST(LoopSpecTest, WithoutLoopsItIsTheOneLoopOfLoopId) {
  const auto specs = ParseLoopSpecs({}, "loop1", "plant.yaml", {"w.txt", "w.txt"});
  ASSERT_EQ(specs.size(), 1u);
  EXPECT_EQ(specs[0].loop_id, "loop1");
  EXPECT_EQ(specs[0].scenario, "plant.yaml");
}

TEST(LoopSpecTest, EachLoopTakesItsScenarioOrTheDefault) {
  const auto specs =
      ParseLoopSpecs({"a", "b=other.yaml", "c=x=y.yaml"}, "ignored", "default.yaml", {});
  ASSERT_EQ(specs.size(), 3u);
  EXPECT_EQ(specs[0].loop_id, "a");
  EXPECT_EQ(specs[0].scenario, "default.yaml");
  EXPECT_EQ(specs[1].loop_id, "b");
  EXPECT_EQ(specs[1].scenario, "other.yaml");
  EXPECT_EQ(specs[2].loop_id, "c");
  EXPECT_EQ(specs[2].scenario, "x=y.yaml");  // only the first '=' separates
}

TEST(LoopSpecTest, RefusesBadIdsMissingScenariosAndRepeats) {
  EXPECT_THROW(ParseLoopSpecs({"=s.yaml"}, "", "", {}), config::ConfigError);
  EXPECT_THROW(ParseLoopSpecs({std::string(65, 'x')}, "", "s.yaml", {}), config::ConfigError);
  EXPECT_NO_THROW(ParseLoopSpecs({std::string(64, 'x')}, "", "s.yaml", {}));
  EXPECT_THROW(ParseLoopSpecs({"a"}, "", "", {}), config::ConfigError);
  EXPECT_THROW(ParseLoopSpecs({}, "loop1", "", {}), config::ConfigError);
  EXPECT_THROW(ParseLoopSpecs({"a", "b", "a=t.yaml"}, "", "s.yaml", {}), config::ConfigError);
}

TEST(LoopSpecTest, SeveralLoopsNeedTheirOwnWeightFiles) {
  EXPECT_THROW(ParseLoopSpecs({"a", "b"}, "", "s.yaml", {"w.txt"}), config::ConfigError);
  EXPECT_NO_THROW(ParseLoopSpecs({"a", "b"}, "", "s.yaml", {"w_{loop}.txt", ""}));
  EXPECT_NO_THROW(ParseLoopSpecs({"a"}, "", "s.yaml", {"w.txt"}));  // one loop: any name
}

TEST(LoopSpecTest, ForLoopReplacesEveryPlaceholder) {
  EXPECT_EQ(ForLoop("out/{loop}/w_{loop}.txt", "a"), "out/a/w_a.txt");
  EXPECT_EQ(ForLoop("w.txt", "a"), "w.txt");
  EXPECT_EQ(ForLoop("", "a"), "");
  EXPECT_EQ(ForLoop("w_{loop}.txt", "{loop}"), "w_{loop}.txt");  // no endless replacement
}

}  // namespace
}  // namespace neurodmc::controller
