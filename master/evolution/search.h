// The search-algorithm seam: the experiment's `algorithm` picks the loop,
// and both use the same operators (operators.h, generation.h MakeChild), the
// same evaluator (the dispatcher), the same checkpoint hook and resume:
// - GENERATIONAL: the paper's GA (evolution.h, RunEvolution);
// - MAP_ELITES: quality diversity over body descriptors (map_elites.h).
// A new algorithm is a file pair beside these and one case here.
#pragma once

#include "master/evolution/evolution.h"
#include "master/evolution/map_elites.h"

namespace molecube {

inline EvolutionOutcome RunSearch(const ExperimentConfig& config, Evaluator& evaluator,
                                  EvolutionOptions options) {
  switch (config.algorithm) {
    case Algorithm::kMapElites:
      return RunMapElites(config, evaluator, std::move(options));
    case Algorithm::kGenerational:
      break;
  }
  return RunEvolution(config, evaluator, std::move(options));
}

}  // namespace molecube
