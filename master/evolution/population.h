// A generation's creatures: who they are, where they came from, and how
// they scored. The engine keeps a population in rank order once ranked
// (best first); the run store saves it, and a saved ranked population is
// all that is needed to compute the next generation (resume).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/evaluation.h"
#include "common/genome.h"
#include "master/evolution/operator_kind.h"

namespace molecube {

// generation * kIdsPerGeneration + slot: "3000017" is generation 3, slot
// 17, readable in logs and reports. Kept creatures keep their id.
using IndividualId = uint64_t;
inline constexpr uint64_t kIdsPerGeneration = 1'000'000;
inline IndividualId MakeId(int generation, int slot) {
  return static_cast<uint64_t>(generation) * kIdsPerGeneration + static_cast<uint64_t>(slot);
}
inline int GenerationOfId(IndividualId id) {
  return static_cast<int>(id / kIdsPerGeneration);
}

// How a creature was made.
struct Origin {
  std::optional<OperatorKind> op;  // none: a random creature of generation 0
  bool fallback = false;  // op was not achievable; one directive of parent_a was changed instead
  std::optional<IndividualId> parent_a;
  std::optional<IndividualId> parent_b;  // the donor of a crossover
  friend bool operator==(const Origin&, const Origin&) = default;
};

struct Individual {
  IndividualId id = 0;
  int born = 0;  // the generation that made it
  Genome genome;
  uint64_t hash = 0;  // GenomeHash(genome)
  Origin origin;
  std::optional<EvaluationResult> result;  // none until evaluated
  // Results compare by SameOutcome: the simulator's wall time is not part
  // of who a creature is.
  friend bool operator==(const Individual& a, const Individual& b);
};

struct Population {
  int generation = 0;
  std::vector<Individual> individuals;  // best first once ranked
  friend bool operator==(const Population&, const Population&) = default;
};

// A hash over every genome and fitness of a ranked population, in rank
// order: two runs agree exactly when their digests do (summary.json's
// population_digest). 16 hex digits.
std::string PopulationDigest(const Population& ranked);

}  // namespace molecube
