// Random valid genomes of 2-6 modules for the tests of the master and of
// the worker's service, from a seed.
#pragma once

#include <cstdint>
#include <vector>

#include "common/random_creature.h"
#include "common/rng.h"

namespace molecube::testing {

inline std::vector<Genome> RandomGenomes(int count, uint64_t seed) {
  Rng rng(seed);
  RandomCreatureOptions options;
  std::vector<Genome> genomes;
  for (int i = 0; i < count; ++i)
    genomes.push_back(RandomCreature(2 + i % 5, options, rng));
  return genomes;
}

}  // namespace molecube::testing
