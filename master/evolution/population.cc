#include "master/evolution/population.h"

#include <bit>

#include "common/check.h"
#include "common/hash.h"

namespace molecube {

bool operator==(const Individual& a, const Individual& b) {
  if (a.id != b.id || a.born != b.born || a.hash != b.hash || !(a.origin == b.origin) ||
      !(a.genome == b.genome) || a.result.has_value() != b.result.has_value()) {
    return false;
  }
  return !a.result || a.result->SameOutcome(*b.result);
}

std::string PopulationDigest(const Population& ranked) {
  std::vector<uint8_t> bytes;
  auto put = [&bytes](uint64_t value) {
    for (int i = 0; i < 8; ++i)
      bytes.push_back(static_cast<uint8_t>(value >> (8 * i)));
  };
  for (const Individual& individual : ranked.individuals) {
    MOLECUBE_CHECK(individual.result.has_value(), "individual {} has no result to digest",
                   individual.id);
    put(individual.hash);
    put(std::bit_cast<uint64_t>(individual.result->fitness));
    put(static_cast<uint64_t>(individual.result->status));
  }
  return HashToHex(HashBytes(bytes));
}

}  // namespace molecube
