// MAP-Elites with a fitness of the test's own (no physics): the archive
// fills and its QD score never falls, parents come from the archive, the
// same seed gives the same archive, and a resume from the stored batches
// gives the archive of the uninterrupted run; with --verify-elites a liar's
// results never enter the archive, which is the honest run's.
#include "master/evolution/map_elites.h"

#include <map>

#include <gtest/gtest.h>

#include "tests/master/test_evaluators.h"

namespace molecube {
namespace {

std::set<Cell> Target() {
  std::set<Cell> cells;
  for (int y = 0; y <= 4; ++y)
    cells.insert({0, y, 0});
  for (int x = -2; x <= 2; ++x)
    cells.insert({x, 2, 0});
  return cells;
}

ExperimentConfig QdConfig() {
  ExperimentConfig c;
  MapElitesConfig grid;
  grid.axes = {{Descriptor::kModuleCount, 11, 2, 13}, {Descriptor::kLimbCount, 4, 1, 5}};
  c.algorithm = AlgorithmChoice::Of(grid);
  c.population_size = 48;
  c.min_modules = 2;
  c.max_modules = 12;
  c.seed = 9;
  c.stop.generations = 12;
  return c;
}

TEST(MapElites, TheArchiveFillsAndItsScoreNeverFalls) {
  const ExperimentConfig config = QdConfig();
  testing::ShapeEvaluator evaluator(Target());
  std::map<IndividualId, Individual> seen;
  std::vector<Population> batches;
  EvolutionOptions options;
  options.on_generation = [&](const Population& batch, const GenerationStats&) {
    batches.push_back(batch);
    for (const Individual& i : batch.individuals)
      seen[i.id] = i;
    return true;
  };
  const EvolutionOutcome outcome = RunMapElites(config, evaluator, options);
  ASSERT_EQ(batches.size(), 12u);
  ASSERT_TRUE(outcome.archive);
  EXPECT_GT(outcome.archive->occupied, 20u);
  EXPECT_EQ(outcome.archive->cells, 44u);
  // Batch b + 1's parents are elites of the archive after batch b.
  double last_score = -1e300;
  for (size_t b = 0; b < batches.size(); ++b) {
    const Archive after = ReplayArchive(config, static_cast<int>(b), [&](int g) {
      return batches[static_cast<size_t>(g)];
    });
    EXPECT_GE(after.QdScore(-10), last_score);
    last_score = after.QdScore(-10);
    if (b + 1 == batches.size())
      break;
    for (const Individual& child : batches[b + 1].individuals) {
      ASSERT_TRUE(child.origin.parent_a);
      const Individual& parent = seen.at(*child.origin.parent_a);
      const std::optional<Individual>& elite = after.elite(after.CellOf(parent.genome));
      ASSERT_TRUE(elite);
      EXPECT_EQ(elite->id, parent.id) << "batch " << b + 1 << " child " << child.id;
    }
  }
  EXPECT_EQ(outcome.archive->qd_score, last_score);
  // The final ranking is the archive's elites, best first.
  EXPECT_EQ(outcome.final_ranked.individuals.size(), outcome.archive->occupied);
  for (const Individual& e : outcome.final_ranked.individuals)
    EXPECT_LE(e.result->fitness, outcome.final_ranked.individuals.front().result->fitness);
}

TEST(MapElites, AResumeFromTheStoredBatchesGivesTheSameArchive) {
  const ExperimentConfig config = QdConfig();
  testing::ShapeEvaluator evaluator(Target());
  std::vector<Population> stored;
  EvolutionOptions straight;
  straight.on_generation = [&](const Population& batch, const GenerationStats&) {
    stored.push_back(batch);
    return true;
  };
  const EvolutionOutcome whole = RunMapElites(config, evaluator, straight);

  for (int stop_after : {0, 4, 10}) {
    EvolutionOptions resumed;
    resumed.resume_from = stored[static_cast<size_t>(stop_after)];
    resumed.load_generation = [&](int g) {
      return stored[static_cast<size_t>(g)];
    };
    const EvolutionOutcome rest = RunMapElites(config, evaluator, resumed);
    EXPECT_EQ(rest.archive->digest, whole.archive->digest) << "resumed after " << stop_after;
    EXPECT_EQ(PopulationDigest(rest.final_ranked), PopulationDigest(whole.final_ranked));
  }
  // And another seed gives another archive.
  ExperimentConfig other = config;
  other.seed = 10;
  EXPECT_NE(RunMapElites(other, evaluator, {}).archive->digest, whole.archive->digest);
}

TEST(MapElites, VerifiedEntrantsKeepALiarOutOfTheArchive) {
  const ExperimentConfig config = QdConfig();
  testing::ShapeEvaluator honest(Target());
  const EvolutionOutcome straight = RunMapElites(config, honest, {});

  testing::LyingEvaluator pool(honest);
  std::vector<Population> stored;
  EvolutionOptions options;
  options.verify_kept = true;
  options.on_generation = [&](const Population& batch, const GenerationStats&) {
    stored.push_back(batch);
    return true;
  };
  const EvolutionOutcome verified = RunMapElites(config, pool, options);
  ASSERT_GT(pool.lies(), 100);
  // Only the results that would enter the archive were verified, not every
  // lie nor every result; every lie was among them (it ranks above any
  // honest result of its cell), and caught.
  EXPECT_LT(pool.verified(), config.population_size * config.stop.generations);
  EXPECT_EQ(pool.caught(), pool.lies());
  EXPECT_GT(pool.rounds(), config.stop.generations);  // a lie caught lets another in
  EXPECT_EQ(verified.archive->digest, straight.archive->digest);
  EXPECT_EQ(verified.archive->qd_score, straight.archive->qd_score);
  EXPECT_EQ(PopulationDigest(verified.final_ranked), PopulationDigest(straight.final_ranked));
  for (const Individual& elite : verified.final_ranked.individuals)
    EXPECT_EQ(elite.result->worker, "honest") << elite.id;
  // The stored batches (the insertion log) replay to the honest archive.
  const Archive replayed = ReplayArchive(config, config.stop.generations - 1, [&](int g) {
    return stored[static_cast<size_t>(g)];
  });
  EXPECT_EQ(replayed.Digest(), straight.archive->digest);
}

}  // namespace
}  // namespace molecube
