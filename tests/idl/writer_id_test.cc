// A writer's id: its GUID in hex, as readers and the writer see it; written into a reused
// string without allocating (a hot standby formats the primary's every sample).
#include "idl/writer_id.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/support/malloc_counter.h"

namespace neurodmc::dds {
namespace {

eprosima::fastrtps::rtps::InstanceHandle_t Handle(unsigned char first) {
  eprosima::fastrtps::rtps::InstanceHandle_t handle;
  for (std::size_t i = 0; i < 16; ++i) handle.value[i] = static_cast<unsigned char>(first + i);
  return handle;
}

TEST(WriterIdTest, IsTheGuidInHexGuidPrefixFirst) {
  EXPECT_EQ(WriterId(Handle(0xf0)), "f0f1f2f3f4f5f6f7f8f9fafbfcfdfeff");
  EXPECT_EQ(WriterId(Handle(0x00)), "000102030405060708090a0b0c0d0e0f");
  // Ordered as the GUIDs: a greater first octet, a greater id.
  EXPECT_LT(WriterId(Handle(0x01)), WriterId(Handle(0x02)));
}

TEST(WriterIdTest, FormattingIntoAReusedStringDoesNotAllocate) {
  if (!neurodmc::testing::MallocCounter::supported()) GTEST_SKIP() << "no allocation hook";
  std::string id;
  FormatWriterId(Handle(0x10), &id);  // the first call sizes the string
  const neurodmc::testing::MallocCounter counter;
  for (unsigned char k = 0; k < 100; ++k) FormatWriterId(Handle(k), &id);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(id, WriterId(Handle(99)));
}

}  // namespace
}  // namespace neurodmc::dds
