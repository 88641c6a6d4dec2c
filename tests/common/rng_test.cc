// The project's RNG: our distributions give the same numbers on every
// machine (golden values), stay in range, and streams differ.
#include "common/rng.h"

#include <gtest/gtest.h>

namespace molecube {
namespace {

const std::vector<int64_t> kGoldenDraws = {-27, 65, 15, 71, -57};

TEST(Rng, GoldenSequence) {
  Rng rng = Rng::ForStream(42, 7);
  std::vector<int64_t> draws;
  for (int i = 0; i < 5; ++i)
    draws.push_back(rng.UniformInt(-100, 100));
  EXPECT_EQ(draws, kGoldenDraws);
}

TEST(Rng, UniformIntStaysInRangeAndCoversIt) {
  Rng rng(3);
  std::vector<int> seen(7, 0);
  for (int i = 0; i < 7000; ++i) {
    const int64_t v = rng.UniformInt(-3, 3);
    ASSERT_GE(v, -3);
    ASSERT_LE(v, 3);
    seen[v + 3]++;
  }
  for (int count : seen)
    EXPECT_GT(count, 800);
}

TEST(Rng, UniformRealInUnitInterval) {
  Rng rng(4);
  for (int i = 0; i < 10000; ++i) {
    const double x = rng.UniformReal();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
  }
}

TEST(Rng, StreamsOfOneSeedDiffer) {
  Rng a = Rng::ForStream(1, 0), b = Rng::ForStream(1, 1), c = Rng::ForStream(2, 0);
  const uint64_t x = a.NextU64(), y = b.NextU64(), z = c.NextU64();
  EXPECT_NE(x, y);
  EXPECT_NE(x, z);
  EXPECT_EQ(Rng::ForStream(1, 0).NextU64(), x);
}

}  // namespace
}  // namespace molecube
