#include "tools/monitor/vector_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace neurodmc::monitor {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(VectorTextTest, RoundTripsEveryDoubleBitForBit) {
  const std::vector<double> values{0.1,
                                   -0.0,
                                   1.0 / 3.0,
                                   std::numeric_limits<double>::denorm_min(),
                                   std::numeric_limits<double>::max(),
                                   -std::numeric_limits<double>::lowest(),
                                   std::nextafter(1.0, 2.0),
                                   1e-300,
                                   12345678.9};
  const std::vector<double> back = DecodeVector(EncodeVector(values));
  ASSERT_EQ(back.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) EXPECT_TRUE(SameBits(back[i], values[i])) << i;
}

TEST(VectorTextTest, IsJsonWithNullForNanAndHugeNumbersForInfinity) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(EncodeVector({}), "[]");
  EXPECT_EQ(EncodeVector({0.1, -0.0, 3.0}), "[0.1,-0,3]");
  EXPECT_EQ(EncodeVector({std::nan(""), inf, -inf}), "[null,1e999,-1e999]");
  const std::vector<double> back = DecodeVector("[null, 1e999 ,-1e999]");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_TRUE(std::isnan(back[0]));
  EXPECT_EQ(back[1], inf);
  EXPECT_EQ(back[2], -inf);
  EXPECT_TRUE(DecodeVector("[ ]").empty());
}

TEST(VectorTextTest, RefusesWhatIsNotAVector) {
  for (const char* text : {"", "[", "1,2", "[1,,2]", "[1,x]", "[1,2", "[,]"}) {
    EXPECT_THROW(DecodeVector(text), std::invalid_argument) << text;
  }
}

TEST(VectorTextTest, FormatExactIsTheShortestRoundTrip) {
  EXPECT_EQ(FormatExact(0.1), "0.1");
  EXPECT_EQ(FormatExact(-0.0), "-0");
  EXPECT_EQ(FormatExact(std::nan("")), "nan");
  EXPECT_EQ(FormatExact(-std::numeric_limits<double>::infinity()), "-inf");
  const double third = 1.0 / 3.0;
  EXPECT_TRUE(SameBits(std::strtod(FormatExact(third).c_str(), nullptr), third));
}

}  // namespace
}  // namespace neurodmc::monitor
