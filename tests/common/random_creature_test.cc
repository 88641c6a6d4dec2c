// Random creatures: valid, of the asked size, the size uniform in [min, max],
// and the same creature for the same seed.
#include "common/random_creature.h"

#include <map>
#include <set>

#include <gtest/gtest.h>

#include "common/hash.h"

namespace molecube {
namespace {

constexpr const char* kGoldenHash = "ab342a74f9e3f12d";

TEST(RandomCreature, ExactSizeAndValid) {
  RandomCreatureOptions options;
  Rng rng(1);
  for (int n : {1, 2, 8, 16, 30}) {
    for (int i = 0; i < 50; ++i) {
      const Genome g = RandomCreature(n, options, rng);
      ASSERT_EQ(static_cast<int>(g.modules.size()), n);
      ASSERT_TRUE(CheckGenome(g, options.limits, options.controller).ok());
    }
  }
}

TEST(RandomCreature, ModuleCountIsUniform) {
  RandomCreatureOptions options;
  options.limits = {8, 30, 4};
  Rng rng(2);
  std::map<int, int> counts;
  const int draws = 23 * 400;
  for (int i = 0; i < draws; ++i)
    counts[static_cast<int>(RandomCreature(options, rng).modules.size())]++;
  ASSERT_EQ(counts.size(), 23u);
  EXPECT_EQ(counts.begin()->first, 8);
  EXPECT_EQ(counts.rbegin()->first, 30);
  for (const auto& [n, c] : counts) {
    EXPECT_GT(c, 300) << n;  // expected 400; 5 sigma is ~100
    EXPECT_LT(c, 500) << n;
  }
}

TEST(RandomCreature, SameSeedSameCreature) {
  RandomCreatureOptions options;
  options.passive_fraction = 0.25;
  Rng a(99), b(99);
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(RandomCreature(options, a), RandomCreature(options, b));
}

TEST(RandomCreature, GoldenHashGuardsCrossMachineReproducibility) {
  // Our RNG and distributions are fixed, so this value must never change
  // (on any machine or standard library) unless the generator does.
  RandomCreatureOptions options;
  Rng rng = Rng::ForStream(1234, 0);
  const Genome g = RandomCreature(12, options, rng);
  const Genome again = [&] {
    Rng r = Rng::ForStream(1234, 0);
    return RandomCreature(12, options, r);
  }();
  EXPECT_EQ(GenomeHash(g), GenomeHash(again));
  EXPECT_EQ(HashToHex(GenomeHash(g)), kGoldenHash);
}

}  // namespace
}  // namespace molecube
