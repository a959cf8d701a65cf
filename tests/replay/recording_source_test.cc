#include "tools/replay/recording_source.h"

#include <gtest/gtest.h>

namespace neurodmc::replay {
namespace {

// Five samples from sequence 10; a disturbance on the even ones; set points recorded at 10
// and 13; no control recorded for sample 12 (it was rejected).
Recording Five() {
  Recording r;
  r.source = "test.sqlite";
  r.sample_time = 3.0;
  for (int i = 0; i < 5; ++i) {
    ReplaySample s;
    s.sequence_number = 10 + static_cast<std::uint64_t>(i);
    s.sample_time = 3.0 * (10 + i);
    s.measurement = {1.0 * i, -1.0 * i};
    if (i % 2 == 0) s.disturbance = std::vector<double>{0.5 * i};
    if (i == 0) s.set_point = std::vector<double>{96.25, 0.5};
    if (i == 3) s.set_point = std::vector<double>{97.0, 0.5};
    if (i != 2) s.recorded_u = std::vector<double>{1.95, 1.71};
    r.samples.push_back(s);
  }
  return r;
}

TEST(RecordingSourceTest, PlaysTheRecordedValuesWithTheSetPointInForce) {
  const Recording recording = Five();
  RecordingSource source(recording, {});
  const plant::SourceShape shape = source.shape();
  EXPECT_EQ(shape.samples, 5);
  EXPECT_EQ(shape.cycle_length, 0);  // no ISE
  EXPECT_EQ(shape.num_outputs, 2);
  plant::PlantSample sample;
  for (long k = 0; k < 5; ++k) {
    source.Fill(k, &sample);
    const ReplaySample& recorded = recording.samples[static_cast<std::size_t>(k)];
    EXPECT_EQ(sample.sequence_number, recorded.sequence_number);
    EXPECT_EQ(sample.sample_time, recorded.sample_time);
    EXPECT_EQ(std::vector<double>(sample.measurement.data(),
                                  sample.measurement.data() + sample.measurement.size()),
              recorded.measurement);
    EXPECT_EQ(sample.disturbance.size(), recorded.disturbance ? 1 : 0) << "sample " << k;
    const double x_d = k < 3 ? 96.25 : 97.0;
    ASSERT_EQ(sample.setpoint.size(), 2);
    EXPECT_EQ(sample.setpoint[0], x_d) << "sample " << k;
    EXPECT_EQ(sample.output_deviation.size(), 0);
    // Sample 12 was answered by a status only: a status answers it.
    EXPECT_EQ(sample.status_answers, k == 2);
    EXPECT_EQ(source.Apply(k, Eigen::VectorXd()), plant::AdvanceStatus::kOk);
  }
}

TEST(RecordingSourceTest, EachTickIsWhenTheNextSampleIsDue) {
  const Recording recording = Five();
  RecordingSource source(recording, {0.0, 0.1, 0.25, 0.3, 0.4});
  EXPECT_DOUBLE_EQ(source.TickSeconds(0), 0.1);
  EXPECT_DOUBLE_EQ(source.TickSeconds(1), 0.25);
  EXPECT_DOUBLE_EQ(source.TickSeconds(3), 0.4);
  EXPECT_DOUBLE_EQ(source.TickSeconds(4), 0.4);  // the last: nothing more is due
  RecordingSource lockstep(recording, {});
  EXPECT_DOUBLE_EQ(lockstep.TickSeconds(2), 0.0);
}

TEST(RecordingSourceTest, OffsetsOfAnotherLengthAndAnEmptyRecordingAreRefused) {
  const Recording recording = Five();
  EXPECT_THROW(RecordingSource(recording, {0.0, 1.0}), RecordingError);
  const Recording empty;
  EXPECT_THROW(RecordingSource(empty, {}), RecordingError);
}

}  // namespace
}  // namespace neurodmc::replay
