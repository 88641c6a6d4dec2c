// Making generations. Generation 0 is random valid creatures; generation
// g+1 is computed from the ranked generation g alone, with the Rng stream
// (seed, g+1): so a run is the same on any number of workers, and a saved
// ranked generation is enough to resume.
#pragma once

#include "master/evolution/experiment_config.h"
#include "master/evolution/operators.h"
#include "master/evolution/population.h"

namespace molecube {

// The operator context of an experiment: its limits, directives and attempts.
OperatorContext OperatorContextOf(const ExperimentConfig& config);

// config.population_size random creatures, module counts uniform in
// [min_modules, max_modules], none evaluated.
Population InitialPopulation(const ExperimentConfig& config);

// The next generation: the KeptCount() best of `ranked` unchanged, with
// their ids and results (they are not simulated again), then children, one
// per remaining slot: an operator drawn by the configured rates, parents
// drawn among the kept, the fallback when the operator is not achievable.
// Precondition: `ranked` is evaluated, ranked, and has population_size members.
Population NextGeneration(const Population& ranked, const ExperimentConfig& config);

}  // namespace molecube
