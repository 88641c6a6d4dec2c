#include "master/evolution/generation.h"

#include "common/check.h"
#include "common/hash.h"
#include "common/random_creature.h"
#include "master/evolution/selection.h"

namespace molecube {

namespace {

// A crossover's donor: another kept creature when there is one.
int SelectDonor(int parent, int kept, const ExperimentConfig& config, Rng& rng) {
  int donor = SelectParent(kept, config, rng);
  for (int attempt = 0; donor == parent && kept > 1 && attempt < config.operator_attempts;
       ++attempt) {
    donor = SelectParent(kept, config, rng);
  }
  return donor;
}

}  // namespace

OperatorKind DrawOperator(const ExperimentConfig& config, Rng& rng) {
  double total = 0;
  for (double r : config.rates)
    total += r;
  const double u = rng.UniformReal() * total;
  double cumulative = 0;
  int last_possible = 0;
  for (int i = 0; i < kOperatorCount; ++i) {
    const double r = config.rates[static_cast<size_t>(i)];
    if (r <= 0)
      continue;
    cumulative += r;
    last_possible = i;
    if (u < cumulative)
      return OperatorAt(i);
  }
  return OperatorAt(last_possible);  // u within rounding of the total
}

Individual MakeChild(OperatorKind op, const Individual& parent, const Individual* donor,
                     const OperatorContext& ctx, IndividualId id, int generation, Rng& rng) {
  Individual child;
  child.id = id;
  child.born = generation;
  child.origin.op = op;
  child.origin.parent_a = parent.id;
  if (donor)
    child.origin.parent_b = donor->id;
  Child made = ApplyOperator(op, parent.genome, donor ? donor->genome : parent.genome, ctx, rng);
  if (made) {
    child.genome = std::move(*made);
  } else {
    child.origin.fallback = true;
    child.origin.parent_b.reset();
    child.genome = DirectiveFallback(parent.genome, ctx, rng);
  }
  child.hash = GenomeHash(child.genome);
  return child;
}

OperatorContext OperatorContextOf(const ExperimentConfig& config) {
  return {config.Limits(), config.sim.controller, config.passive_fraction,
          config.operator_attempts};
}

Population InitialPopulation(const ExperimentConfig& config) {
  return RandomPopulation(config, 0);
}

Population RandomPopulation(const ExperimentConfig& config, int generation) {
  Rng rng = Rng::ForStream(config.seed, static_cast<uint64_t>(generation));
  const RandomCreatureOptions options{config.Limits(), config.sim.controller,
                                      config.passive_fraction};
  Population population;
  population.generation = generation;
  for (int slot = 0; slot < config.population_size; ++slot) {
    Individual individual;
    individual.id = MakeId(generation, slot);
    individual.born = generation;
    individual.genome = RandomCreature(options, rng);
    individual.hash = GenomeHash(individual.genome);
    population.individuals.push_back(std::move(individual));
  }
  return population;
}

Population NextGeneration(const Population& ranked, const ExperimentConfig& config) {
  MOLECUBE_CHECK(static_cast<int>(ranked.individuals.size()) == config.population_size,
                 "a ranked generation of {} individuals, where the population is {}",
                 ranked.individuals.size(), config.population_size);
  const int generation = ranked.generation + 1;
  const int kept = config.KeptCount();
  Rng rng = Rng::ForStream(config.seed, static_cast<uint64_t>(generation));
  const OperatorContext ctx = OperatorContextOf(config);

  Population next;
  next.generation = generation;
  next.individuals.assign(ranked.individuals.begin(), ranked.individuals.begin() + kept);
  for (int slot = kept; slot < config.population_size; ++slot) {
    const OperatorKind op = DrawOperator(config, rng);
    const int a = SelectParent(kept, config, rng);
    const Individual* donor =
        IsCrossover(op) ? &ranked.individuals[SelectDonor(a, kept, config, rng)] : nullptr;
    next.individuals.push_back(MakeChild(op, ranked.individuals[a], donor, ctx,
                                         MakeId(generation, slot), generation, rng));
  }
  return next;
}

}  // namespace molecube
