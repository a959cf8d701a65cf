// KeySpec checks: an unknown key anywhere in a file is named with its path and the nearest
// known key; a Markdown reference is drawn from the same tree.
#include "tools/config/key_schema.h"

#include <gtest/gtest.h>

#include <string>

#include "common/config_error.h"

namespace neurodmc::config {
namespace {

const KeySpec kSchema{
    "Test file",
    "map",
    "",
    "",
    "a file for the test",
    {
        {"dmc",
         "map",
         "",
         "required",
         "tuning",
         {{"move_suppression", "list", "", "required", "Λ | weights", {}},
          {"output_weights", "list", "", "required", "Γ", {}}}},
        {"signals",
         "list of maps",
         "",
         "required",
         "",
         {{"name", "string", "", "required", "", {}}, {"unit", "string", "", "none", "", {}}}},
        {"plant", "path", "", "required", "", {}},
    }};

// The message of the ConfigError that checking @p yaml throws ("" if none).
std::string ErrorOf(const std::string& yaml) {
  try {
    CheckKnownKeys(YAML::Load(yaml), kSchema, "file.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(KeySchemaTest, TheNearestKeyForgivesOneSlipAndNotMore) {
  const std::vector<std::string> known{"move_suppression", "learning_rate", "operating_point",
                                       "learner",          "experiments",   "plant"};
  EXPECT_EQ(NearestKey("move_supression", known), "move_suppression");  // a deletion
  EXPECT_EQ(NearestKey("learnig_rate", known), "learning_rate");
  EXPECT_EQ(NearestKey("operating_piont", known), "operating_point");  // a swap
  EXPECT_EQ(NearestKey("lerner", known), "learner");
  EXPECT_EQ(NearestKey("experimnets", known), "experiments");
  EXPECT_EQ(NearestKey("Plant", known), "plant");  // keys are case-sensitive
  EXPECT_EQ(NearestKey("weights", known), "");     // nothing near: no guess
  EXPECT_EQ(NearestKey("x", {}), "");
}

TEST(KeySchemaTest, AKnownTreePasses) {
  EXPECT_EQ(ErrorOf("dmc: {move_suppression: [1], output_weights: [1]}\n"
                    "signals: [{name: a}, {name: b, unit: m}]\nplant: p.yaml\n"),
            "");
  // Values are the readers' business: a scalar where a map is expected passes here.
  EXPECT_EQ(ErrorOf("dmc: 3\n"), "");
}

TEST(KeySchemaTest, AnUnknownKeyIsNamedWithItsPathAndTheNearestKnownKey) {
  EXPECT_EQ(ErrorOf("dmc:\n  move_supression: [1]\n"),
            "file.yaml: key 'dmc.move_supression': unknown key (did you mean "
            "'move_suppression'?)");
  EXPECT_EQ(ErrorOf("plnat: p.yaml\n"),
            "file.yaml: key 'plnat': unknown key (did you mean 'plant'?)");
  // In a list of maps, the entry's index is part of the path.
  EXPECT_EQ(ErrorOf("signals: [{name: a}, {name: b, unti: m}]\n"),
            "file.yaml: key 'signals[1].unti': unknown key (did you mean 'unit'?)");
}

TEST(KeySchemaTest, AKeyNearNothingListsTheKeysThere) {
  EXPECT_EQ(ErrorOf("dmc:\n  horizon: 3\n"),
            "file.yaml: key 'dmc.horizon': unknown key (the keys here are move_suppression, "
            "output_weights)");
}

TEST(KeySchemaTest, TheFirstUnknownKeyInFileOrderIsReported) {
  EXPECT_NE(ErrorOf("aaa: 1\nbbb: 2\n").find("'aaa'"), std::string::npos);
}

TEST(KeySchemaTest, TheReferenceHasATablePerMapInSchemaOrder) {
  const std::string reference = KeyReferenceMarkdown(kSchema);
  const auto top = reference.find("### `(top level)`");
  const auto dmc = reference.find("### `dmc`");
  const auto signals = reference.find("### `signals`");
  ASSERT_NE(top, std::string::npos) << reference;
  ASSERT_NE(dmc, std::string::npos) << reference;
  ASSERT_NE(signals, std::string::npos) << reference;
  EXPECT_LT(top, dmc);
  EXPECT_LT(dmc, signals);
  // A '|' in a cell is escaped, or it would split the row.
  EXPECT_NE(reference.find("| `move_suppression` | list |  | required | Λ \\| weights |"),
            std::string::npos)
      << reference;
  EXPECT_EQ(reference.find("### `plant`"), std::string::npos) << "a value has no table";
}

}  // namespace
}  // namespace neurodmc::config
