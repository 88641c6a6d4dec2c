#include "master/evolution/search.h"

#include <fmt/format.h>

#include "common/check.h"
#include "common/kind_registry.h"

namespace molecube {

namespace {
using Registry = KindRegistry<AlgorithmKind>;
}  // namespace

EvolutionOutcome SearchAlgorithm::Ended(const ExperimentConfig&, Population last_ranked,
                                        const GenerationStats& last, StopReason reason,
                                        const std::function<Population(int)>&) const {
  return {std::move(last_ranked), last, reason, std::nullopt};
}

bool RegisterAlgorithmKind(const AlgorithmKind& kind) {
  MOLECUBE_CHECK(!kind.name.empty() && kind.algorithm != nullptr && kind.defaults != nullptr,
                 "a search algorithm kind needs a name, its runtime and its defaults");
  return Registry::Register(kind);
}

const AlgorithmKind* FindAlgorithmKind(std::string_view name) {
  return Registry::Find(name);
}

std::vector<std::string> AlgorithmKindNames() {
  return Registry::Names();
}

AlgorithmChoice AlgorithmOfName(std::string_view name) {
  if (const AlgorithmKind* kind = FindAlgorithmKind(name))
    return kind->defaults();
  return AlgorithmChoice::Unregistered(std::string(name));
}

std::string AlgorithmError(const ExperimentConfig& config) {
  const AlgorithmKind* kind = FindAlgorithmKind(config.algorithm.kind());
  if (kind == nullptr) {
    return fmt::format("algorithm = \"{}\" is not a registered search algorithm ({})",
                       config.algorithm.kind(), fmt::join(AlgorithmKindNames(), ", "));
  }
  return kind->error != nullptr ? kind->error(config) : "";
}

const SearchAlgorithm& AlgorithmOf(const ExperimentConfig& config) {
  const AlgorithmKind* kind = FindAlgorithmKind(config.algorithm.kind());
  MOLECUBE_CHECK(kind != nullptr, "search algorithm {} is not registered", config.algorithm.kind());
  return *kind->algorithm;
}

}  // namespace molecube
