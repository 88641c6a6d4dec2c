#include "master/evolution/selection.h"

#include <algorithm>

#include "common/check.h"

namespace molecube {

bool RanksAbove(const Individual& a, const Individual& b) {
  MOLECUBE_CHECK(a.result && b.result, "ranking individuals {} and {}: one has no result", a.id,
                 b.id);
  // EvalStatus orders OK < UNSTABLE < INVALID: a lower status ranks higher.
  if (a.result->status != b.result->status)
    return a.result->status < b.result->status;
  if (a.result->status == EvalStatus::kOk && a.result->fitness != b.result->fitness) {
    return a.result->fitness > b.result->fitness;
  }
  if (a.hash != b.hash)
    return a.hash < b.hash;
  return a.id < b.id;
}

void RankPopulation(Population* population) {
  std::sort(population->individuals.begin(), population->individuals.end(), RanksAbove);
}

int SelectParent(int kept, const ExperimentConfig& config, Rng& rng) {
  MOLECUBE_CHECK(kept >= 1, "keeping {} of a population", kept);
  if (config.parent_selection == ParentSelection::kUniform) {
    return static_cast<int>(rng.UniformInt(0, kept - 1));
  }
  // The population is ranked, so the best entrant is the lowest rank.
  int best = kept;
  for (int i = 0; i < config.tournament_size; ++i) {
    best = std::min(best, static_cast<int>(rng.UniformInt(0, kept - 1)));
  }
  return best;
}

}  // namespace molecube
