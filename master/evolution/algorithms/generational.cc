// GENERATIONAL: the paper's GA (master/evolution/evolution.h). Each
// generation keeps its best kept_fraction and breeds the rest from them.
#include "master/evolution/search.h"

namespace molecube {
namespace {

class Generational final : public SearchAlgorithm {
 public:
  EvolutionOutcome Run(const ExperimentConfig& config, Evaluator& evaluator,
                       EvolutionOptions options) const override {
    return RunEvolution(config, evaluator, std::move(options));
  }
  int FreshPerGeneration(const ExperimentConfig& config) const override {
    return config.population_size - config.KeptCount();
  }
};
const Generational kGenerational;

const bool kRegistered = RegisterAlgorithmKind({
    .name = GenerationalSpec::kKind,
    .algorithm = &kGenerational,
    .defaults = DefaultAlgorithm,
});

}  // namespace
}  // namespace molecube
