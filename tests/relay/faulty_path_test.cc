// One faulty path: what goes out, in which order, and the counts of what it did.
#include "tools/relay/faulty_path.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <vector>

namespace neurodmc::relay {
namespace {

// Offers samples 0..n-1 and returns what went out, in order.
std::vector<int> Pass(FaultyPath<int>& path, int n, std::vector<Fate>* fates = nullptr) {
  std::vector<int> out;
  const auto send = [&](const int& s) {
    out.push_back(s);
    return true;
  };
  for (int k = 0; k < n; ++k) {
    const Fate fate = path.Offer(k, send);
    if (fates != nullptr) fates->push_back(fate);
  }
  return out;
}

FaultSpec Only(double FaultSpec::*share, double value) {
  FaultSpec spec;
  spec.*share = value;
  return spec;
}

TEST(FaultyPathTest, ACleanPathSendsEverySampleOnceInOrder) {
  FaultyPath<int> path(FaultSpec{}, 1);
  std::vector<int> expected(50);
  for (int k = 0; k < 50; ++k) expected[static_cast<std::size_t>(k)] = k;
  EXPECT_EQ(Pass(path, 50), expected);
  EXPECT_EQ(path.counters().received, 50u);
  EXPECT_EQ(path.counters().sent, 50u);
}

TEST(FaultyPathTest, AReorderedSampleArrivesRightBehindTheNextOne) {
  FaultyPath<int> path(Only(&FaultSpec::reorder, 1.0), 1);
  std::vector<int> out;
  const auto send = [&](const int& s) {
    out.push_back(s);
    return true;
  };
  EXPECT_EQ(path.Offer(0, send), Fate::kReorder);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(path.held(), 1u);
  path.Offer(1, send);  // held too; 0 is now due
  EXPECT_EQ(out, std::vector<int>({0}));
  path.Flush(send);
  EXPECT_EQ(out, std::vector<int>({0, 1}));
  EXPECT_EQ(path.counters().reordered, 2u);
}

TEST(FaultyPathTest, ADelayedSampleIsOvertakenByItsNumberOfSamples) {
  FaultSpec spec;
  spec.delay = 0.2;
  spec.delay_samples = 2;
  FaultyPath<int> path(spec, 3);
  std::vector<Fate> fates;
  const std::vector<int> out = Pass(path, 200, &fates);
  for (int k = 0; k < 200; ++k) {
    if (fates[static_cast<std::size_t>(k)] != Fate::kDelay) continue;
    const auto at = std::find(out.begin(), out.end(), k);
    if (at == out.end()) {
      EXPECT_GE(k, 198) << "only the last two are still held";
      continue;
    }
    // Exactly the samples k+1 and k+2 went out before it that were not held themselves.
    int overtaken = 0;
    for (auto it = out.begin(); it != at; ++it) overtaken += *it > k ? 1 : 0;
    int expected = 0;
    for (int j = k + 1; j <= k + 2; ++j) {
      expected += fates[static_cast<std::size_t>(j)] == Fate::kForward ? 1 : 0;
    }
    EXPECT_EQ(overtaken, expected) << "sample " << k;
  }
  EXPECT_GT(path.counters().delayed, 20u);
}

TEST(FaultyPathTest, EverySampleIsAccountedFor) {
  FaultSpec spec;
  spec.loss = 0.1;
  spec.duplicate = 0.05;
  spec.reorder = 0.05;
  spec.delay = 0.05;
  FaultyPath<int> path(spec, 7);
  const std::vector<int> out = Pass(path, 10000);
  const PathCounters& c = path.counters();
  EXPECT_EQ(c.received, 10000u);
  EXPECT_EQ(c.sent, out.size());
  EXPECT_EQ(c.sent + c.dropped + path.held(), c.received + c.duplicated);
  std::map<int, int> copies;
  for (int s : out) ++copies[s];
  EXPECT_EQ(static_cast<std::uint64_t>(10000 - copies.size()), c.dropped + path.held());
  int twice = 0;
  for (const auto& [s, n] : copies) twice += n == 2 ? 1 : 0;
  EXPECT_EQ(static_cast<std::uint64_t>(twice), c.duplicated);
  EXPECT_FALSE(std::is_sorted(out.begin(), out.end()));
}

TEST(FaultyPathTest, TheHoldIsBoundedAndWhatDoesNotFitGoesOutAtOnce) {
  FaultSpec spec;
  spec.delay = 1.0;
  spec.delay_samples = 1000;
  FaultyPath<int> path(spec, 1, /*capacity=*/8);
  const std::vector<int> out = Pass(path, 100);
  EXPECT_EQ(path.held(), 8u);
  EXPECT_EQ(path.counters().overflowed, 92u);
  EXPECT_EQ(out.size(), 92u);
}

TEST(FaultyPathTest, ABlackoutLosesWhatComesAndWhatIsHeld) {
  FaultyPath<int> path(Only(&FaultSpec::reorder, 0.5), 1);
  Pass(path, 20);
  const std::size_t held = path.held();
  path.SetBlackout(true);
  EXPECT_EQ(path.held(), 0u);
  int sent = 0;
  for (int k = 20; k < 30; ++k) {
    path.Offer(k, [&](const int&) {
      ++sent;
      return true;
    });
  }
  EXPECT_EQ(sent, 0);
  EXPECT_EQ(path.counters().blacked_out, held + 10);
  path.SetBlackout(false);
  const std::uint64_t before = path.counters().sent;
  Pass(path, 10);
  EXPECT_GT(path.counters().sent, before);
}

TEST(FaultyPathTest, AWriteTheFarSideRefusesIsCounted) {
  FaultyPath<int> path(FaultSpec{}, 1);
  path.Offer(0, [](const int&) { return false; });
  EXPECT_EQ(path.counters().write_failures, 1u);
  EXPECT_EQ(path.counters().sent, 0u);
}

}  // namespace
}  // namespace neurodmc::relay
