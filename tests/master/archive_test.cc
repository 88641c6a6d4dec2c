// The MAP-Elites archive: binning at and beyond the edges, which offers take
// a cell, and that the archive after many random offers does not depend on
// their order (so a batch's results may arrive in any order).
#include "master/evolution/archive.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "common/hash.h"
#include "common/random_creature.h"
#include "common/rng.h"

namespace molecube {
namespace {

Individual Evaluated(const Genome& genome, IndividualId id, double fitness,
                     EvalStatus status = EvalStatus::kOk) {
  Individual i;
  i.id = id;
  i.genome = genome;
  i.hash = GenomeHash(genome);
  EvaluationResult r;
  r.status = status;
  r.fitness = status == EvalStatus::kOk ? fitness : 0;
  i.result = r;
  return i;
}

TEST(Archive, BinsCoverTheRangeAndClampBeyondIt) {
  const ArchiveAxis axis{Descriptor::kModuleCount, 4, 0, 8};
  EXPECT_EQ(BinOf(axis, -3), 0);
  EXPECT_EQ(BinOf(axis, 0), 0);
  EXPECT_EQ(BinOf(axis, 1.99), 0);
  EXPECT_EQ(BinOf(axis, 2), 1);
  EXPECT_EQ(BinOf(axis, 7.99), 3);
  EXPECT_EQ(BinOf(axis, 8), 3);
  EXPECT_EQ(BinOf(axis, 100), 3);
  const Archive archive({{Descriptor::kModuleCount, 3, 0, 3}, {Descriptor::kLimbCount, 2, 0, 2}});
  EXPECT_EQ(archive.cell_count(), 6u);
  for (size_t cell = 0; cell < 6; ++cell) {
    const std::vector<int> bins = archive.BinsOfCell(cell);
    EXPECT_EQ(static_cast<size_t>(bins[0] * 2 + bins[1]), cell);
  }
}

TEST(Archive, AnEmptyCellTakesAnyOkCreatureAndAFullOneOnlyABetterOne) {
  Rng rng(3);
  RandomCreatureOptions options;
  const Genome small = RandomCreature(2, options, rng);
  const Genome also_small = RandomCreature(2, options, rng);
  const Genome big = RandomCreature(9, options, rng);
  Archive archive({{Descriptor::kModuleCount, 5, 0, 10}});
  EXPECT_FALSE(archive.Offer(Evaluated(small, 1, 0, EvalStatus::kUnstable)));
  EXPECT_FALSE(archive.Offer(Evaluated(small, 2, 0, EvalStatus::kInvalid)));
  EXPECT_TRUE(archive.Offer(Evaluated(small, 3, 1.0)));
  EXPECT_FALSE(archive.Offer(Evaluated(also_small, 4, 0.5)));  // same cell, worse
  EXPECT_TRUE(archive.Offer(Evaluated(also_small, 5, 2.0)));   // same cell, better
  EXPECT_TRUE(archive.Offer(Evaluated(big, 6, -3.0)));         // another cell
  EXPECT_EQ(archive.Occupied(), (std::vector<size_t>{1, 4}));
  EXPECT_EQ(archive.elite(1)->id, 5u);
  EXPECT_DOUBLE_EQ(archive.Coverage(), 2.0 / 5);
  EXPECT_DOUBLE_EQ(archive.QdScore(-10), (2.0 + 10) + (-3.0 + 10));
}

TEST(Archive, TheOrderOfOffersDoesNotChangeTheArchive) {
  Rng rng(5);
  RandomCreatureOptions options;
  options.limits.max_modules = 16;
  std::vector<Individual> offers;
  for (int i = 0; i < 300; ++i) {
    const Genome g = RandomCreature(1 + static_cast<int>(rng.UniformInt(0, 15)), options, rng);
    // Few distinct fitnesses, so ties are common and broken by hash and id.
    const double fitness = static_cast<double>(rng.UniformInt(0, 4));
    offers.push_back(Evaluated(g, static_cast<IndividualId>(i), fitness,
                               rng.Bernoulli(0.1) ? EvalStatus::kUnstable : EvalStatus::kOk));
  }
  const std::vector<ArchiveAxis> axes{{Descriptor::kModuleCount, 8, 0, 16},
                                      {Descriptor::kSymmetry, 4, 0, 1},
                                      {Descriptor::kLimbCount, 3, 0, 6}};
  Archive first(axes);
  for (const Individual& i : offers)
    first.Offer(i);
  EXPECT_GT(first.Occupied().size(), 10u);
  for (int round = 0; round < 20; ++round) {
    std::vector<Individual> shuffled = offers;
    for (size_t i = shuffled.size() - 1; i > 0; --i) {
      std::swap(shuffled[i],
                shuffled[static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(i)))]);
    }
    Archive again(axes);
    for (const Individual& i : shuffled)
      again.Offer(i);
    ASSERT_EQ(again.Digest(), first.Digest()) << "round " << round;
    ASSERT_EQ(again.Occupied(), first.Occupied());
  }
}

}  // namespace
}  // namespace molecube
