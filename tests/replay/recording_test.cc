// SelectRange: a partial replay keeps its samples and starts from the set point in force.
#include "tools/replay/recording.h"

#include <gtest/gtest.h>

namespace neurodmc::replay {
namespace {

Recording Numbered(int n) {
  Recording r;
  r.source = "test.csv";
  for (int k = 0; k < n; ++k) {
    ReplaySample s;
    s.sequence_number = static_cast<std::uint64_t>(k);
    s.sample_time = 3.0 * k;
    s.measurement = {static_cast<double>(k)};
    if (k == 0 || k == 4) s.set_point = std::vector<double>{10.0 + k};
    r.samples.push_back(s);
  }
  return r;
}

TEST(RecordingTest, SelectRangeKeepsTheRangeAndCarriesTheSetPointInForce) {
  const Recording r = SelectRange(Numbered(10), 6, 8);
  ASSERT_EQ(r.samples.size(), 3u);
  EXPECT_EQ(r.samples[0].sequence_number, 6u);
  EXPECT_EQ(r.samples[2].sequence_number, 8u);
  ASSERT_TRUE(r.samples[0].set_point);
  EXPECT_EQ(*r.samples[0].set_point, std::vector<double>{14.0});  // set at 4
  EXPECT_FALSE(r.samples[1].set_point);

  const Recording start = SelectRange(Numbered(10), 4, 5);
  EXPECT_EQ(*start.samples[0].set_point, std::vector<double>{14.0});
  const Recording all = SelectRange(Numbered(10), 0, 100);
  EXPECT_EQ(all.samples.size(), 10u);
}

TEST(RecordingTest, AnEmptyRangeIsAnError) {
  try {
    SelectRange(Numbered(10), 20, 30);
    FAIL() << "no error";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("from 20 to 30 (it holds 0 to 9)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace neurodmc::replay
