#include "master/evolution/statistics.h"

#include <vector>

#include "common/check.h"

namespace molecube {

GenerationStats ComputeStats(const Population& ranked, const ExperimentConfig& config) {
  GenerationStats stats;
  stats.generation = ranked.generation;
  stats.population = static_cast<int>(ranked.individuals.size());
  const int kept = config.KeptCount();
  std::vector<double> fitness;  // in rank order, so best first
  for (int rank = 0; rank < stats.population; ++rank) {
    const Individual& individual = ranked.individuals[rank];
    MOLECUBE_CHECK(individual.result.has_value(), "individual {} has no result for the statistics",
                   individual.id);
    switch (individual.result->status) {
      case EvalStatus::kOk:
        ++stats.ok;
        fitness.push_back(individual.result->fitness);
        break;
      case EvalStatus::kUnstable:
        ++stats.unstable;
        break;
      case EvalStatus::kInvalid:
        ++stats.invalid;
        break;
    }
    ++stats.module_counts[static_cast<int>(individual.genome.modules.size())];
    if (individual.born != ranked.generation) {
      ++stats.elites_reused;
      continue;
    }
    ++stats.new_individuals;
    if (!individual.origin.op)
      continue;  // a random creature of generation 0
    OperatorStats& op = stats.operators[static_cast<size_t>(*individual.origin.op)];
    ++op.applied;
    if (individual.origin.fallback) {
      ++op.fallbacks;
      if (rank < kept)
        ++stats.fallback_kept;
    } else if (rank < kept) {
      ++op.kept;
    }
  }
  if (!ranked.individuals.empty()) {
    stats.best_modules = static_cast<int>(ranked.individuals.front().genome.modules.size());
  }
  if (!fitness.empty()) {
    stats.best = fitness.front();
    stats.worst = fitness.back();
    double sum = 0;
    for (double f : fitness)
      sum += f;
    stats.mean = sum / static_cast<double>(fitness.size());
    const size_t n = fitness.size();
    // Descending order: the middle element, or the mean of the two middle ones.
    stats.median = n % 2 == 1 ? fitness[n / 2] : (fitness[n / 2 - 1] + fitness[n / 2]) / 2.0;
  }
  return stats;
}

}  // namespace molecube
