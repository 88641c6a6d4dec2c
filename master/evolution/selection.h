// Ranking and parent selection. The ranking is a total order that depends
// only on the results and the genomes, never on the order results arrived
// in: OK above UNSTABLE above INVALID, OK by fitness (higher first), then
// by genome hash, then by id.
#pragma once

#include "common/rng.h"
#include "master/evolution/experiment_config.h"
#include "master/evolution/population.h"

namespace molecube {

// True when `a` ranks above `b`. Both must be evaluated.
bool RanksAbove(const Individual& a, const Individual& b);

// Sorts best first. Precondition: every individual is evaluated.
void RankPopulation(Population* population);

// The rank (0 = best) of a parent drawn among the `kept` best: uniformly,
// or the best of config.tournament_size uniform draws.
int SelectParent(int kept, const ExperimentConfig& config, Rng& rng);

}  // namespace molecube
