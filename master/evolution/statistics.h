// What a generation looked like: fitness figures, body sizes, statuses, and
// how each operator fared. Computed from a ranked population alone, so a
// resumed run and the run store get the same figures as the original run.
#pragma once

#include <array>
#include <map>

#include "master/evolution/experiment_config.h"
#include "master/evolution/population.h"

namespace molecube {

struct OperatorStats {
  int applied = 0;    // children of this generation for which the operator was drawn
  int fallbacks = 0;  // ... of which it was not achievable (the fallback was used)
  int kept = 0;  // ... of which the operator's own child (not a fallback) ranks in the kept set
  friend bool operator==(const OperatorStats&, const OperatorStats&) = default;
};

struct GenerationStats {
  int generation = 0;
  int population = 0;
  int new_individuals = 0;  // made this generation and evaluated for it
  int elites_reused = 0;    // kept from the previous generation, not evaluated again
  // Fitness over the OK individuals (module units); all 0 when none is OK.
  double best = 0, mean = 0, median = 0, worst = 0;
  int best_modules = 0;  // module count of the best individual
  int ok = 0, unstable = 0, invalid = 0;
  std::map<int, int> module_counts;  // modules -> individuals
  std::array<OperatorStats, kOperatorCount> operators{};
  int fallback_kept = 0;  // fallback children that rank in the kept set
  friend bool operator==(const GenerationStats&, const GenerationStats&) = default;
};

// Precondition: `ranked` is evaluated and ranked.
GenerationStats ComputeStats(const Population& ranked, const ExperimentConfig& config);

}  // namespace molecube
