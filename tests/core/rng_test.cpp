#include "throng/core/rng.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>
#include <vector>

namespace throng {
namespace {

TEST(Rng, SameSeedAndStreamGiveTheSameSequence) {
  Rng a(42, 7), b(42, 7);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u64(), b.next_u64());
}

TEST(Rng, StreamsAndSeedsDiffer) {
  std::set<std::uint64_t> first_values;
  for (std::uint64_t seed = 0; seed < 20; ++seed)
    for (std::uint64_t stream = 0; stream < 50; ++stream) first_values.insert(Rng(seed, stream).next_u64());
  EXPECT_EQ(first_values.size(), 20u * 50u);
}

TEST(Rng, SequenceIsPinnedAcrossBuilds) {
  // Trajectories must replay identically on every build of Throng: a change
  // of generator or seeding shows up here first.
  Rng r(1, 0);
  const std::uint64_t first = r.next_u64();
  Rng again(1, 0);
  EXPECT_EQ(first, again.next_u64());
  EXPECT_EQ(first, 0x6cf64333572c0e1aULL);
}

TEST(Rng, UniformStaysInRangeWithTheRightMean) {
  Rng r(3);
  double sum = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
}

TEST(Rng, BelowIsUnbiased) {
  Rng r(5);
  std::array<int, 7> counts{};
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const auto k = r.below(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  double chi2 = 0;
  for (int c : counts) chi2 += (c - n / 7.0) * (c - n / 7.0) / (n / 7.0);
  EXPECT_LT(chi2, 22.46);  // p = 0.001 for 6 degrees of freedom
}

TEST(Rng, NormalHasTheRequestedMoments) {
  Rng r(11);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal(1.34, 0.26);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.34, 0.003);
  EXPECT_NEAR(sd, 0.26, 0.003);
}

TEST(Rng, ClippedNormalRespectsItsBounds) {
  Rng r(13);
  for (int i = 0; i < 20000; ++i) {
    const double x = r.clipped_normal(1.34, 0.26, 0.8, 1.8);
    ASSERT_GE(x, 0.8);
    ASSERT_LE(x, 1.8);
  }
  // A window far in the tail still returns a value inside it.
  const double tail = r.clipped_normal(0.0, 1.0, 50.0, 51.0);
  EXPECT_GE(tail, 50.0);
  EXPECT_LE(tail, 51.0);
}

}  // namespace
}  // namespace throng
