// Generations: elitism, the realized operator mix, ranking that ignores
// arrival order, statistics, and the determinism resume relies on.
#include "master/evolution/generation.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "common/proto_codec.h"
#include "master/evolution/evolution.h"
#include "master/evolution/selection.h"
#include "master/evolution/statistics.h"
#include "tests/master/test_evaluators.h"

namespace molecube {
namespace {

ExperimentConfig SmallConfig(int population = 64) {
  ExperimentConfig c;
  c.population_size = population;
  c.min_modules = 4;
  c.max_modules = 12;
  c.seed = 42;
  c.stop.generations = 8;
  return c;
}

Population EvaluatedFirstGeneration(const ExperimentConfig& config) {
  testing::HashEvaluator evaluator;
  Population p = InitialPopulation(config);
  CompleteGeneration(&p, config, evaluator);
  return p;
}

TEST(Generation, InitialPopulationIsValidAndSized) {
  const ExperimentConfig config = SmallConfig();
  const Population p = InitialPopulation(config);
  ASSERT_EQ(p.individuals.size(), 64u);
  for (const Individual& i : p.individuals) {
    EXPECT_TRUE(CheckGenome(i.genome, config.Limits(), config.sim.controller).ok());
    EXPECT_FALSE(i.result.has_value());
    EXPECT_FALSE(i.origin.op.has_value());
    EXPECT_EQ(i.born, 0);
  }
  EXPECT_EQ(InitialPopulation(config), p);
}

TEST(Generation, KeptCreaturesCarryOverUnchangedWithTheirResults) {
  const ExperimentConfig config = SmallConfig();
  const Population ranked = EvaluatedFirstGeneration(config);
  const Population next = NextGeneration(ranked, config);
  ASSERT_EQ(next.individuals.size(), 64u);
  EXPECT_EQ(next.generation, 1);
  const int kept = config.KeptCount();
  for (int i = 0; i < kept; ++i)
    EXPECT_EQ(next.individuals[i], ranked.individuals[i]);
  for (int i = kept; i < 64; ++i) {
    const Individual& child = next.individuals[i];
    EXPECT_FALSE(child.result.has_value());
    EXPECT_EQ(child.id, MakeId(1, i));
    EXPECT_EQ(child.born, 1);
    ASSERT_TRUE(child.origin.parent_a.has_value());
    // Parents are drawn among the kept only.
    auto rank_of = [&](IndividualId id) {
      for (int r = 0; r < 64; ++r) {
        if (ranked.individuals[r].id == id)
          return r;
      }
      return -1;
    };
    EXPECT_LT(rank_of(*child.origin.parent_a), kept);
    if (child.origin.parent_b) {
      EXPECT_LT(rank_of(*child.origin.parent_b), kept);
    }
    EXPECT_EQ(child.origin.parent_b.has_value(),
              IsCrossover(*child.origin.op) && !child.origin.fallback);
    EXPECT_TRUE(CheckGenome(child.genome, config.Limits(), config.sim.controller).ok());
  }
}

TEST(Generation, RealizedOperatorMixMatchesTheRates) {
  ExperimentConfig config = SmallConfig(20000);
  const Population ranked = EvaluatedFirstGeneration(config);
  Population next = NextGeneration(ranked, config);
  const int children = config.population_size - config.KeptCount();
  std::array<int, kOperatorCount> drawn{};
  for (const Individual& i : next.individuals) {
    if (i.born == 1)
      ++drawn[static_cast<size_t>(*i.origin.op)];
  }
  for (int k = 0; k < kOperatorCount; ++k) {
    const double p = config.rates[static_cast<size_t>(k)] / (1.0 - config.kept_fraction);
    const double expected = children * p;
    const double sigma = std::sqrt(children * p * (1 - p));
    EXPECT_LE(std::abs(drawn[static_cast<size_t>(k)] - expected), 4 * sigma + 1e-9)
        << OperatorName(OperatorAt(k)) << ": " << drawn[static_cast<size_t>(k)] << " of "
        << children << ", expected " << expected;
  }
  // The statistics count the same draws.
  testing::HashEvaluator evaluator;
  const GenerationStats stats = CompleteGeneration(&next, config, evaluator);
  for (int k = 0; k < kOperatorCount; ++k) {
    EXPECT_EQ(stats.operators[static_cast<size_t>(k)].applied, drawn[static_cast<size_t>(k)]);
  }
}

TEST(Generation, RankingIgnoresArrivalOrder) {
  const ExperimentConfig config = SmallConfig(256);
  const Population ranked = EvaluatedFirstGeneration(config);
  Population shuffled = ranked;
  std::mt19937 shuffle(3);
  std::shuffle(shuffled.individuals.begin(), shuffled.individuals.end(), shuffle);
  RankPopulation(&shuffled);
  EXPECT_EQ(shuffled, ranked);
  // OK above UNSTABLE above INVALID, OK by fitness.
  for (size_t i = 1; i < ranked.individuals.size(); ++i) {
    const EvaluationResult& a = *ranked.individuals[i - 1].result;
    const EvaluationResult& b = *ranked.individuals[i].result;
    ASSERT_LE(a.status, b.status);
    if (a.status == EvalStatus::kOk && b.status == EvalStatus::kOk) {
      ASSERT_GE(a.fitness, b.fitness);
    }
  }
}

TEST(Generation, TiesAreBrokenByGenomeHash) {
  Individual a, b;
  EvaluationResult r;
  r.fitness = 2.0;
  r.status = EvalStatus::kOk;
  a.result = b.result = r;
  a.hash = 5;
  b.hash = 9;
  a.id = 100;
  b.id = 1;
  EXPECT_TRUE(RanksAbove(a, b));
  EXPECT_FALSE(RanksAbove(b, a));
}

TEST(Generation, TournamentFavoursTheBest) {
  ExperimentConfig config = SmallConfig();
  config.parent_selection = ParentSelection::kTournament;
  config.tournament_size = 3;
  Rng rng(5);
  double sum_tournament = 0, sum_uniform = 0;
  ExperimentConfig uniform = config;
  uniform.parent_selection = ParentSelection::kUniform;
  for (int i = 0; i < 10000; ++i) {
    const int t = SelectParent(16, config, rng);
    ASSERT_GE(t, 0);
    ASSERT_LT(t, 16);
    sum_tournament += t;
    sum_uniform += SelectParent(16, uniform, rng);
  }
  // Expected ranks: 7.5 uniform; the minimum of 3 draws of 0..15 has mean
  // sum_k ((16 - k) / 16)^3 = 14400 / 4096 = 3.516. Standard errors ~0.05.
  EXPECT_NEAR(sum_uniform / 10000, 7.5, 0.2);
  EXPECT_NEAR(sum_tournament / 10000, 3.516, 0.2);
}

TEST(Generation, StatisticsDescribeTheRankedPopulation) {
  const ExperimentConfig config = SmallConfig(256);
  Population ranked = EvaluatedFirstGeneration(config);
  const GenerationStats s = ComputeStats(ranked, config);
  EXPECT_EQ(s.ok + s.unstable + s.invalid, 256);
  EXPECT_GT(s.unstable, 0);
  EXPECT_GT(s.invalid, 0);
  EXPECT_EQ(s.best, ranked.individuals.front().result->fitness);
  EXPECT_GE(s.best, s.median);
  EXPECT_GE(s.median, s.worst);
  EXPECT_GT(s.mean, s.worst);
  EXPECT_LT(s.mean, s.best);
  int counted = 0;
  for (const auto& [modules, n] : s.module_counts) {
    EXPECT_GE(modules, 4);
    EXPECT_LE(modules, 12);
    counted += n;
  }
  EXPECT_EQ(counted, 256);
  EXPECT_EQ(s.new_individuals, 256);
  EXPECT_EQ(s.elites_reused, 0);
}

TEST(Generation, KeptCountsOnlyChildrenInTheKeptSet) {
  const ExperimentConfig config = SmallConfig(128);
  testing::HashEvaluator evaluator;
  Population next = NextGeneration(EvaluatedFirstGeneration(config), config);
  const GenerationStats s = CompleteGeneration(&next, config, evaluator);
  EXPECT_EQ(s.elites_reused, config.KeptCount());
  EXPECT_EQ(s.new_individuals, 128 - config.KeptCount());
  int kept_children = 0;
  for (int r = 0; r < config.KeptCount(); ++r)
    kept_children += next.individuals[r].born == 1;
  int counted = s.fallback_kept;
  int applied = 0;
  for (const OperatorStats& op : s.operators) {
    counted += op.kept;
    applied += op.applied;
    EXPECT_LE(op.kept + op.fallbacks, op.applied);
  }
  EXPECT_EQ(counted, kept_children);
  EXPECT_EQ(applied, s.new_individuals);
}

TEST(Generation, SameSeedSameRun) {
  const ExperimentConfig config = SmallConfig();
  testing::HashEvaluator e1, e2;
  const EvolutionOutcome a = RunEvolution(config, e1);
  const EvolutionOutcome b = RunEvolution(config, e2);
  EXPECT_EQ(a.final_ranked, b.final_ranked);
  EXPECT_EQ(PopulationDigest(a.final_ranked), PopulationDigest(b.final_ranked));
  EXPECT_EQ(a.final_ranked.generation, 7);
  EXPECT_EQ(a.reason, StopReason::kGenerations);
  ExperimentConfig other = config;
  other.seed = 43;
  testing::HashEvaluator e3;
  EXPECT_NE(PopulationDigest(RunEvolution(other, e3).final_ranked),
            PopulationDigest(a.final_ranked));
}

// A ranked generation saved (its genomes through the protobuf codec, as the
// run store keeps them) and loaded again gives the very next generation.
Population SavedAndLoaded(const Population& ranked, const ExperimentConfig& config) {
  Population loaded = ranked;
  for (Individual& i : loaded.individuals) {
    const v1::Genome proto = GenomeToProto(i.genome);
    v1::Genome parsed;
    EXPECT_TRUE(parsed.ParseFromString(proto.SerializeAsString()));
    Genome g;
    EXPECT_TRUE(GenomeFromProto(parsed, config.sim.max_modules, &g).ok());
    i.genome = g;
  }
  return loaded;
}

TEST(Generation, RecomputedFromASavedGenerationEqualsTheOriginal) {
  const ExperimentConfig config = SmallConfig();
  std::vector<Population> history;
  testing::HashEvaluator evaluator;
  EvolutionOptions options;
  options.on_generation = [&](const Population& ranked, const GenerationStats&) {
    history.push_back(ranked);
    return true;
  };
  const EvolutionOutcome full = RunEvolution(config, evaluator, options);
  ASSERT_EQ(history.size(), 8u);

  const Population saved = SavedAndLoaded(history[4], config);
  Population recomputed = NextGeneration(saved, config);
  CompleteGeneration(&recomputed, config, evaluator);
  EXPECT_EQ(recomputed, history[5]);

  testing::HashEvaluator fresh;
  EvolutionOptions resume;
  resume.resume_from = saved;
  const EvolutionOutcome resumed = RunEvolution(config, fresh, resume);
  EXPECT_EQ(PopulationDigest(resumed.final_ranked), PopulationDigest(full.final_ranked));
  EXPECT_EQ(resumed.final_ranked, full.final_ranked);
}

TEST(Generation, KeptCreaturesAreNotEvaluatedAgain) {
  const ExperimentConfig config = SmallConfig();
  testing::HashEvaluator evaluator;
  RunEvolution(config, evaluator);
  const int per_generation = config.population_size - config.KeptCount();
  EXPECT_EQ(evaluator.evaluated(), config.population_size + 7 * per_generation);
}

}  // namespace
}  // namespace molecube

namespace molecube {
namespace {

// Results that would be stored wrong stop the run in every build, not only
// in the checked one (common/check.h): a ranking, a digest or statistics
// over an individual with no result is a broken invariant.
TEST(GenerationDeathTest, AnIndividualWithoutAResultStopsTheRunInEveryBuild) {
  Individual scored, unscored;
  scored.id = 1;
  scored.result = EvaluationResult{};
  unscored.id = 2;
  EXPECT_DEATH(RanksAbove(scored, unscored),
               "check failed.*individuals 1 and 2: one has no result");
  Population ranked;
  ranked.individuals = {scored, unscored};
  EXPECT_DEATH(PopulationDigest(ranked), "check failed.*individual 2 has no result to digest");
}

}  // namespace
}  // namespace molecube
