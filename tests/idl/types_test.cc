// The wire types: plain registered names, XCDR1 bytes, exact serialisation, the IDL rules.
#include "idl/types.h"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "idl/guarded_type_support.h"
#include "tests/idl/test_support.h"

namespace neurodmc::dds {
namespace {

using testing::MakeSample;

template <class T>
class WireTypeTest : public ::testing::Test {};
using WireTypes =
    ::testing::Types<neurodmc::Measurement, neurodmc::Disturbance, neurodmc::ControlAction,
                     neurodmc::ControllerStatus, neurodmc::SetPoint, neurodmc::OperatorCommand>;
TYPED_TEST_SUITE(WireTypeTest, WireTypes);

TYPED_TEST(WireTypeTest, RegistersUnderThePlainIdlName) {
  typename TopicTraits<TypeParam>::PubSubType type;
  EXPECT_EQ(type.getName(), std::string(TopicTraits<TypeParam>::kTypeName));
  // No ROS 2 mangling ("neurodmc::dds_::Measurement_").
  EXPECT_EQ(std::string(type.getName()).rfind("neurodmc::", 0), 0u);
  EXPECT_EQ(std::string(type.getName()).find("dds_"), std::string::npos);
}

TYPED_TEST(WireTypeTest, SerialisationRoundTripIsExact) {
  typename TopicTraits<TypeParam>::PubSubType type;
  const TypeParam sample = MakeSample<TypeParam>("loop", 7);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      type.getSerializedSizeProvider(const_cast<TypeParam*>(&sample))());
  ASSERT_TRUE(type.serialize(const_cast<TypeParam*>(&sample), &payload));
  TypeParam back;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  EXPECT_EQ(back, sample);
}

TEST(WireTypes, DoublesKeepTheirBitsIncludingNanAndNegativeZero) {
  MeasurementPubSubType type;
  Measurement sample = testing::MakeMeasurement("loop", 3);
  std::vector<double> values = sample.values();
  std::uint64_t nan_bits = 0x7ff8dead0000beefULL;  // a NaN with a payload
  double nan;
  std::memcpy(&nan, &nan_bits, sizeof nan);
  values.push_back(nan);
  sample.values(values);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  ASSERT_TRUE(type.serialize(&sample, &payload));
  Measurement back;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  ASSERT_EQ(back.values().size(), values.size());
  EXPECT_EQ(std::memcmp(back.values().data(), values.data(), values.size() * sizeof(double)), 0);
}

// The bytes another vendor must see: XCDR1 (plain CDR, little endian, 8-byte alignment of
// 8-byte members relative to the body, no DHEADER). XCDR2 would put the last double at 28.
TEST(WireTypes, MeasurementIsEncodedAsXcdr1) {
  MeasurementPubSubType type;
  Measurement sample;
  sample.loop_id("L");
  sample.sequence_number(3);
  sample.sample_time(1.5);
  sample.values({2.0});
  sample.applied_u({0.5, -0.25});
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  ASSERT_TRUE(type.serialize(&sample, &payload));
  ASSERT_EQ(payload.length, 4u + 64u);
  const unsigned char* p = payload.data;
  EXPECT_EQ(p[0], 0x00);  // encapsulation CDR_LE = 0x0001
  EXPECT_EQ(p[1], 0x01);
  const unsigned char* body = p + 4;
  auto u32 = [&](int at) {
    std::uint32_t v;
    std::memcpy(&v, body + at, sizeof v);
    return v;
  };
  auto u64 = [&](int at) {
    std::uint64_t v;
    std::memcpy(&v, body + at, sizeof v);
    return v;
  };
  auto f64 = [&](int at) {
    double v;
    std::memcpy(&v, body + at, sizeof v);
    return v;
  };
  EXPECT_EQ(u32(0), 2u);  // string length including the terminating NUL
  EXPECT_EQ(body[4], 'L');
  EXPECT_EQ(body[5], '\0');
  EXPECT_EQ(u64(8), 3u);    // sequence_number, aligned to 8
  EXPECT_EQ(f64(16), 1.5);  // sample_time
  EXPECT_EQ(u32(24), 1u);   // sequence length
  EXPECT_EQ(f64(32), 2.0);  // values[0], aligned to 8 (XCDR1)
  EXPECT_EQ(u32(40), 2u);   // applied_u's length
  EXPECT_EQ(f64(48), 0.5);  // applied_u[0], aligned to 8
  EXPECT_EQ(f64(56), -0.25);
}

TEST(WireTypes, LoopIdIsBoundedTo64Characters) {
  Measurement m;
  m.loop_id(testing::LongLoopId());
  EXPECT_EQ(m.loop_id().to_string(), testing::LongLoopId());
  m.loop_id(testing::LongLoopId() + "tail");  // truncated, never an overflow
  EXPECT_EQ(m.loop_id().to_string(), testing::LongLoopId());
}

// A payload whose encapsulation header names no CDR kind (its second byte 0x7f). The
// generated deserialize lets Fast CDR's BadParamException out of read_encapsulation (found
// by tests/fuzz); the type support our readers register refuses the sample instead, and
// Fast DDS then drops it.
TYPED_TEST(WireTypeTest, AMalformedPayloadIsRefusedNotThrown) {
  GuardedPubSubType<typename TopicTraits<TypeParam>::PubSubType> guarded;
  TypeParam sample = MakeSample<TypeParam>("loop", 7);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      guarded.getSerializedSizeProvider(&sample)());
  ASSERT_TRUE(guarded.serialize(&sample, &payload));
  payload.data[1] = 0x7f;
  typename TopicTraits<TypeParam>::PubSubType generated;
  TypeParam back;
  EXPECT_ANY_THROW(generated.deserialize(&payload, &back)) << "what the guard is for";
  bool accepted = true;
  EXPECT_NO_THROW(accepted = guarded.deserialize(&payload, &back));
  EXPECT_FALSE(accepted);
  // The guard changes nothing else: a sound payload still reads back exactly.
  payload.data[1] = 0x01;
  ASSERT_TRUE(guarded.deserialize(&payload, &back));
  EXPECT_EQ(back, sample);
}

TEST(WireTypes, CommandKindsHaveTheirWireOrdinals) {
  // The ordinals are the wire values other vendors see; reordering the enum breaks them.
  EXPECT_EQ(static_cast<int>(neurodmc::LEARNING_ON), 0);
  EXPECT_EQ(static_cast<int>(neurodmc::LEARNING_OFF), 1);
  EXPECT_EQ(static_cast<int>(neurodmc::RESET_WEIGHTS), 2);
  EXPECT_EQ(static_cast<int>(neurodmc::SAVE_WEIGHTS), 3);
  EXPECT_EQ(static_cast<int>(neurodmc::AUTO), 4);
  EXPECT_EQ(static_cast<int>(neurodmc::MANUAL), 5);
}

// The interoperability rules of idl/measurement.idl, checked on the IDL text: every struct
// is @final, nothing is @optional (fastddsgen 2.3 ignores it, other vendors do not), and no
// other extensibility is used.
TEST(WireTypes, IdlFilesFollowTheInteroperabilityRules) {
  const char* names[] = {"measurement",       "disturbance", "control_action",
                         "controller_status", "set_point",   "operator_command"};
  for (const char* name : names) {
    const std::string path = std::string(NEURODMC_SOURCE_DIR) + "/idl/" + name + ".idl";
    std::ifstream in(path);
    ASSERT_TRUE(in) << path;
    // The code without its comments, and its words.
    std::string code, line;
    while (std::getline(in, line)) code += line.substr(0, line.find("//")) + "\n";
    std::vector<std::string> words;
    std::istringstream split(code);
    for (std::string word; split >> word;) words.push_back(word);
    int structs = 0, finals = 0;
    for (std::size_t i = 0; i + 1 < words.size(); ++i) {
      if (words[i] != "struct") continue;
      ++structs;
      if (i > 0 && words[i - 1] == "@final") ++finals;
    }
    EXPECT_GT(structs, 0) << path;
    EXPECT_EQ(structs, finals) << path << ": every struct must be @final";
    EXPECT_EQ(code.find("@optional"), std::string::npos) << path;
    EXPECT_EQ(code.find("@appendable"), std::string::npos) << path;
    EXPECT_EQ(code.find("@mutable"), std::string::npos) << path;
    EXPECT_NE(code.find("module neurodmc"), std::string::npos) << path;
  }
}

}  // namespace
}  // namespace neurodmc::dds
