// The experiment catalog that neurodmc-experiment and the Python module share: each experiment
// found by its subcommand and by its summary.json key, an unknown name refused with the list,
// and --cycles reaching both the training and the random cycles.
#include "tools/experiment/experiment_catalog.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

namespace {

using neurodmc::experiment::Experiments;
using neurodmc::experiment::FindExperiment;

TEST(ExperimentCatalog, FindsEachExperimentByCommandAndByKey) {
  std::set<std::string> keys;
  for (const auto& entry : Experiments()) {
    EXPECT_EQ(&FindExperiment(entry.command), &entry);
    EXPECT_EQ(&FindExperiment(entry.key), &entry);
    EXPECT_TRUE(keys.insert(entry.key).second) << entry.key << " appears twice";
  }
  EXPECT_EQ(FindExperiment("wb-train").key, "wb_train");
  EXPECT_EQ(FindExperiment("wo").scenario, "williams_otto.yaml");
}

TEST(ExperimentCatalog, RefusesAnUnknownNameListingTheKnown) {
  try {
    FindExperiment("wb_nothing");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("wb_nothing"), std::string::npos) << message;
    EXPECT_NE(message.find("wb_train, wb_generalize"), std::string::npos) << message;
  }
}

TEST(ExperimentCatalog, OverrideCyclesSetsTrainingAndRandomCycles) {
  neurodmc::config::Scenario scenario;
  scenario.training.cycles = 30;
  neurodmc::experiment::OverrideCycles(3, &scenario);
  EXPECT_EQ(scenario.training.cycles, 3);
  EXPECT_FALSE(scenario.random.has_value());  // none to set
  scenario.random.emplace();
  scenario.random->cycles = 30;
  neurodmc::experiment::OverrideCycles(4, &scenario);
  EXPECT_EQ(scenario.training.cycles, 4);
  EXPECT_EQ(scenario.random->cycles, 4);
}

}  // namespace
