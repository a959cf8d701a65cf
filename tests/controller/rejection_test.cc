#include "controller/rejection.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace neurodmc::controller {
namespace {

TEST(RejectionTest, EveryReasonHasItsOwnWords) {
  const Rejection all[] = {Rejection::kNone,      Rejection::kWrongLength, Rejection::kNonFinite,
                           Rejection::kDuplicate, Rejection::kOutOfOrder,  Rejection::kSuperseded,
                           Rejection::kMissing,   Rejection::kStale};
  std::set<std::string> texts;
  for (const Rejection why : all) {
    const std::string text = ToString(why);
    EXPECT_NE(text, "unknown");
    texts.insert(text);
  }
  EXPECT_EQ(texts.size(), std::size(all));
  // The log lines the integration tests look for.
  EXPECT_STREQ(ToString(Rejection::kDuplicate), "duplicate sequence number");
}

}  // namespace
}  // namespace neurodmc::controller
