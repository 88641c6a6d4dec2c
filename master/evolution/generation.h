// Making generations. Generation 0 is random valid creatures; generation
// g+1 is computed from the ranked generation g alone, with the Rng stream
// (seed, g+1): so a run is the same on any number of workers, and a saved
// ranked generation is enough to resume.
#pragma once

#include "common/rng.h"
#include "master/evolution/experiment_config.h"
#include "master/evolution/operators.h"
#include "master/evolution/population.h"

namespace molecube {

// The operator context of an experiment: its limits, directives and attempts.
OperatorContext OperatorContextOf(const ExperimentConfig& config);

// An operator drawn with probability proportional to the configured rates.
OperatorKind DrawOperator(const ExperimentConfig& config, Rng& rng);

// A child of `parent` (and `donor`, for a crossover) made by `op`, or by the
// directive fallback when `op` is not achievable; shared by every search
// algorithm (search.h), so they breed alike.
Individual MakeChild(OperatorKind op, const Individual& parent, const Individual* donor,
                     const OperatorContext& ctx, IndividualId id, int generation, Rng& rng);

// config.population_size random creatures, module counts uniform in
// [min_modules, max_modules], none evaluated: generation `generation`, from
// the Rng stream (seed, generation).
Population RandomPopulation(const ExperimentConfig& config, int generation);
// Generation 0: RandomPopulation(config, 0).
Population InitialPopulation(const ExperimentConfig& config);

// The next generation: the KeptCount() best of `ranked` unchanged, with
// their ids and results (they are not simulated again), then children, one
// per remaining slot: an operator drawn by the configured rates, parents
// drawn among the kept, the fallback when the operator is not achievable.
// Precondition: `ranked` is evaluated, ranked, and has population_size members.
Population NextGeneration(const Population& ranked, const ExperimentConfig& config);

}  // namespace molecube
