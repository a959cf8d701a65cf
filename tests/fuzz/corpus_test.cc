// The committed seed corpus still fits the wire: every record of every wire seed decodes
// as its reader decodes it. A change to the IDL that left the seeds behind would let the
// fuzzers start from messages every reader drops, and find nothing while passing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "control_actionPubSubTypes.h"
#include "disturbancePubSubTypes.h"
#include "measurementPubSubTypes.h"
#include "operator_commandPubSubTypes.h"
#include "set_pointPubSubTypes.h"
#include "tests/fuzz/wire_records.h"

namespace neurodmc::fuzz {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> Bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

fs::path Corpus(const std::string& fuzzer) {
  return fs::path(NEURODMC_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / fuzzer;
}

TEST(FuzzCorpusTest, EveryControllerInputSeedDecodes) {
  int records = 0;
  for (const auto& seed : fs::directory_iterator(Corpus("controller_inputs"))) {
    SCOPED_TRACE(seed.path().filename().string());
    const std::vector<std::uint8_t> bytes = Bytes(seed.path());
    ASSERT_FALSE(bytes.empty());
    for (const WireRecord& record : SplitRecords(bytes.data() + 1, bytes.size() - 1)) {
      ++records;
      switch (record.topic) {
        case 0: {
          neurodmc::Measurement m;
          EXPECT_TRUE((Decode<neurodmc::MeasurementPubSubType>(record, &m)));
          EXPECT_EQ(m.loop_id().to_string(), "fuzz");
          break;
        }
        case 1: {
          neurodmc::Disturbance d;
          EXPECT_TRUE((Decode<neurodmc::DisturbancePubSubType>(record, &d)));
          break;
        }
        case 2: {
          neurodmc::SetPoint s;
          EXPECT_TRUE((Decode<neurodmc::SetPointPubSubType>(record, &s)));
          break;
        }
        case 3: {
          neurodmc::OperatorCommand c;
          EXPECT_TRUE((Decode<neurodmc::OperatorCommandPubSubType>(record, &c)));
          break;
        }
        case 4:
          EXPECT_EQ(record.size, 0u) << "a tick carries nothing";
          break;
        default:
          ADD_FAILURE() << "topic " << int{record.topic} << " is none of the five";
      }
    }
  }
  EXPECT_GE(records, 40);
}

TEST(FuzzCorpusTest, EveryPlantControlSeedDecodes) {
  int records = 0;
  for (const auto& seed : fs::directory_iterator(Corpus("plant_control"))) {
    const std::vector<std::uint8_t> bytes = Bytes(seed.path());
    ASSERT_FALSE(bytes.empty());
    for (const WireRecord& record : SplitRecords(bytes.data() + 1, bytes.size() - 1)) {
      ++records;
      neurodmc::ControlAction action;
      EXPECT_TRUE((Decode<neurodmc::ControlActionPubSubType>(record, &action)));
      EXPECT_EQ(action.u().size(), 2u);
    }
  }
  EXPECT_GE(records, 16);
}

TEST(FuzzCorpusTest, EveryFuzzerHasSeeds) {
  for (const char* fuzzer : {"controller_inputs", "plant_control", "scenario_file", "plant_file",
                             "checkpoint_file", "step_response_csv", "pattern_csv", "sample_log"}) {
    SCOPED_TRACE(fuzzer);
    ASSERT_TRUE(fs::is_directory(Corpus(fuzzer)));
    EXPECT_NE(fs::directory_iterator(Corpus(fuzzer)), fs::directory_iterator());
  }
}

}  // namespace
}  // namespace neurodmc::fuzz
