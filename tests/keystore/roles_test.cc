// The role table: six roles over the six topics of the wire contract, and a role found back
// from its grants whatever their order.

#include "tools/keystore/roles.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "idl/topics.h"

namespace neurodmc::keystore {
namespace {

TEST(RolesTest, EveryRoleUsesOnlyTheContractsTopics) {
  const std::set<std::string> topics = {dds::kMeasurementTopic,   dds::kDisturbanceTopic,
                                        dds::kControlActionTopic, dds::kControllerStatusTopic,
                                        dds::kSetPointTopic,      dds::kOperatorCommandTopic};
  ASSERT_EQ(Roles().size(), 7u);
  for (const Role& role : Roles()) {
    for (const std::string& topic : role.publish) EXPECT_EQ(topics.count(topic), 1u) << topic;
    for (const std::string& topic : role.subscribe) EXPECT_EQ(topics.count(topic), 1u) << topic;
  }
  EXPECT_TRUE(FindRole("monitor")->publish.empty());
  EXPECT_EQ(FindRole("monitor")->subscribe.size(), topics.size());
  EXPECT_FALSE(FindRole("boss").has_value());
}

TEST(RolesTest, EachRoleIsFoundFromItsOwnGrantsInAnyOrder) {
  for (const Role& role : Roles()) {
    std::vector<std::string> publish = role.publish;
    std::vector<std::string> subscribe = role.subscribe;
    std::reverse(publish.begin(), publish.end());
    std::reverse(subscribe.begin(), subscribe.end());
    const std::optional<Role> found = RoleOfGrants(publish, subscribe);
    ASSERT_TRUE(found.has_value()) << role.name;
    EXPECT_STREQ(found->name, role.name);
  }
  EXPECT_FALSE(RoleOfGrants({dds::kMeasurementTopic}, {}).has_value());
}

TEST(RolesTest, TheTableNamesEveryRoleAndTopic) {
  const std::string table = RoleTable();
  for (const Role& role : Roles()) EXPECT_NE(table.find(role.name), std::string::npos);
  EXPECT_NE(table.find(dds::kOperatorCommandTopic), std::string::npos);
  EXPECT_EQ(RoleNames(), "plant|controller|monitor|operator|steptest|replay|relay");
}

}  // namespace
}  // namespace neurodmc::keystore
