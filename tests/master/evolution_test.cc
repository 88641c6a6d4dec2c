// The generation loop end to end with a fitness of the test's own: the best
// never gets worse (elitism), a reachable target is reached, and the stop
// criteria end the run when they should; with --verify-elites a liar's
// results never stay in the kept set.
#include "master/evolution/evolution.h"

#include <gtest/gtest.h>

#include "tests/master/test_evaluators.h"

namespace molecube {
namespace {

// A 3 x 3 plate plus a 3-module tower on its centre: 12 cells.
std::set<Cell> Target() {
  std::set<Cell> cells;
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y)
      cells.insert({x, y, 0});
  }
  for (int z = 1; z <= 3; ++z)
    cells.insert({0, 0, z});
  return cells;
}

ExperimentConfig ShapeConfig() {
  ExperimentConfig c;
  c.population_size = 128;
  c.min_modules = 4;
  c.max_modules = 14;
  c.seed = 7;
  c.stop.generations = 30;
  return c;
}

TEST(Evolution, BestNeverDecreasesAndTheTargetIsReached) {
  const ExperimentConfig config = ShapeConfig();
  testing::ShapeEvaluator evaluator(Target());
  std::vector<double> best;
  EvolutionOptions options;
  options.on_generation = [&](const Population&, const GenerationStats& s) {
    best.push_back(s.best);
    return true;
  };
  const EvolutionOutcome outcome = RunEvolution(config, evaluator, options);
  ASSERT_EQ(best.size(), 30u);
  for (size_t g = 1; g < best.size(); ++g)
    EXPECT_GE(best[g], best[g - 1]) << "generation " << g;
  EXPECT_EQ(outcome.last.best, 12.0) << "first generation best " << best.front();
  EXPECT_LT(best.front(), 12.0);
}

TEST(Evolution, StopsAtTheTargetFitness) {
  ExperimentConfig config = ShapeConfig();
  config.stop.target_fitness = 9.0;
  testing::ShapeEvaluator evaluator(Target());
  const EvolutionOutcome outcome = RunEvolution(config, evaluator);
  EXPECT_EQ(outcome.reason, StopReason::kTargetFitness);
  EXPECT_GE(outcome.last.best, 9.0);
  EXPECT_LT(outcome.final_ranked.generation, 29);
}

TEST(Evolution, StopsAtTheGenerationLimit) {
  ExperimentConfig config = ShapeConfig();
  config.stop.generations = 3;
  testing::ShapeEvaluator evaluator(Target());
  const EvolutionOutcome outcome = RunEvolution(config, evaluator);
  EXPECT_EQ(outcome.reason, StopReason::kGenerations);
  EXPECT_EQ(outcome.final_ranked.generation, 2);
}

TEST(Evolution, StopsAtTheTimeLimit) {
  ExperimentConfig config = ShapeConfig();
  config.stop.time_limit_s = 10.0;
  GenerationStats last;
  last.generation = 4;
  EXPECT_EQ(CheckStop(config, last, 9.9), StopReason::kNotYet);
  EXPECT_EQ(CheckStop(config, last, 10.0), StopReason::kTimeLimit);
  // A resumed run counts the time spent before it.
  testing::ShapeEvaluator evaluator(Target());
  EvolutionOptions options;
  options.elapsed_before_s = 11.0;
  EXPECT_EQ(RunEvolution(config, evaluator, options).reason, StopReason::kTimeLimit);
}

TEST(Evolution, TheHookCanStopTheRun) {
  const ExperimentConfig config = ShapeConfig();
  testing::ShapeEvaluator evaluator(Target());
  EvolutionOptions options;
  options.on_generation = [](const Population& p, const GenerationStats&) {
    return p.generation < 2;
  };
  const EvolutionOutcome outcome = RunEvolution(config, evaluator, options);
  EXPECT_EQ(outcome.reason, StopReason::kRequested);
  EXPECT_EQ(outcome.final_ranked.generation, 2);
}

class ShortEvaluator : public Evaluator {
 public:
  std::vector<EvaluationResult> Evaluate(std::span<const Genome>) override { return {}; }
};

TEST(Evolution, AnEvaluatorThatLosesResultsIsAnError) {
  ShortEvaluator evaluator;
  EXPECT_THROW(RunEvolution(ShapeConfig(), evaluator), std::logic_error);
}

TEST(Evolution, AVerifiedKeptSetHoldsOnlyHonestResults) {
  ExperimentConfig config = ShapeConfig();
  config.stop.generations = 8;
  testing::ShapeEvaluator honest(Target());
  const EvolutionOutcome straight = RunEvolution(config, honest);

  testing::LyingEvaluator pool(honest);
  EvolutionOptions options;
  options.verify_kept = true;
  const EvolutionOutcome verified = RunEvolution(config, pool, options);
  ASSERT_GT(pool.lies(), 100);
  EXPECT_EQ(pool.caught(), pool.lies());
  EXPECT_EQ(PopulationDigest(verified.final_ranked), PopulationDigest(straight.final_ranked));
  for (int rank = 0; rank < config.KeptCount(); ++rank) {
    EXPECT_EQ(verified.final_ranked.individuals[static_cast<size_t>(rank)].result->worker,
              "honest");
  }
}

}  // namespace
}  // namespace molecube
