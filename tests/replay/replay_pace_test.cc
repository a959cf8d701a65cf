// WallClockOffsets: the recorded plant time, in seconds, divided by the speed.
#include "tools/replay/replay_pace.h"

#include <gtest/gtest.h>

#include <cmath>

namespace neurodmc::replay {
namespace {

Recording WithTimes(const std::vector<double>& times) {
  Recording r;
  r.sample_time = 3.0;
  for (double t : times) {
    ReplaySample s;
    s.sample_time = t;
    r.samples.push_back(s);
  }
  return r;
}

TEST(ReplayPaceTest, OffsetsAreThePlantTimeInSecondsOverTheSpeed) {
  // 3-min samples from t = 30 min, 60 s per minute, 10 times faster: 18 s apart.
  const auto offsets = WithTimes({30, 33, 36, 42});
  const std::vector<double> got = WallClockOffsets(offsets, 60.0, 10.0);
  EXPECT_EQ(got, (std::vector<double>{0.0, 18.0, 36.0, 72.0}));
  EXPECT_EQ(WallClockOffsets(offsets, 60.0, 1.0).back(), 720.0);
}

TEST(ReplayPaceTest, ASampleWithoutAUsableTimeIsOneSampleTimeLater) {
  const std::vector<double> got =
      WallClockOffsets(WithTimes({0, std::nan(""), 6, 1, 12}), 1.0, 1.0);
  EXPECT_EQ(got, (std::vector<double>{0.0, 3.0, 6.0, 9.0, 12.0}));
}

TEST(ReplayPaceTest, SpeedMustBePositive) {
  EXPECT_THROW(WallClockOffsets(WithTimes({0, 3}), 60.0, 0.0), RecordingError);
  EXPECT_THROW(WallClockOffsets(WithTimes({0, 3}), -1.0, 1.0), RecordingError);
}

}  // namespace
}  // namespace neurodmc::replay
