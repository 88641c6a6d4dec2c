// RANDOM_SEARCH: a baseline for the other algorithms. Each generation
// keeps the best kept_fraction of the last and fills the rest with new
// random creatures (generation.h RandomPopulation): what evolution's
// operators add over blind sampling at the same budget. Added in this file
// only (docs/model.md).
#include <fmt/format.h>

#include "master/evolution/generation.h"
#include "master/evolution/search.h"

namespace molecube {
namespace {

struct RandomSearchSpec {
  static constexpr const char* kKind = "RANDOM_SEARCH";
  friend bool operator==(const RandomSearchSpec&, const RandomSearchSpec&) = default;
};

// The kept best of `ranked`, with their ids and results, then random
// creatures of the next generation's Rng stream in the other slots.
Population NextRandomGeneration(const Population& ranked, const ExperimentConfig& config) {
  Population next = RandomPopulation(config, ranked.generation + 1);
  const int kept = config.KeptCount();
  for (int slot = 0; slot < kept; ++slot)
    next.individuals[static_cast<size_t>(slot)] = ranked.individuals[static_cast<size_t>(slot)];
  return next;
}

class RandomSearch final : public SearchAlgorithm {
 public:
  EvolutionOutcome Run(const ExperimentConfig& config, Evaluator& evaluator,
                       EvolutionOptions options) const override {
    return RunGenerations(config, evaluator, std::move(options), NextRandomGeneration);
  }
  int FreshPerGeneration(const ExperimentConfig& config) const override {
    return config.population_size - config.KeptCount();
  }
  std::string Describe(const ExperimentConfig& config) const override {
    return fmt::format("random search: {} new random creatures a generation, the best {} kept",
                       config.population_size - config.KeptCount(), config.KeptCount());
  }
};
const RandomSearch kRandomSearch;

const bool kRegistered = RegisterAlgorithmKind({
    .name = RandomSearchSpec::kKind,
    .algorithm = &kRandomSearch,
    .defaults =
        [] {
          return AlgorithmChoice::Of(RandomSearchSpec{});
        },
});

}  // namespace
}  // namespace molecube
