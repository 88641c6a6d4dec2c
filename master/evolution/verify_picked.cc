#include "master/evolution/verify_picked.h"

#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "master/evolution/selection.h"

namespace molecube {

void VerifyPicked(Population* population, Evaluator& evaluator, const PickResults& pick) {
  std::set<IndividualId> verified;
  while (true) {
    std::vector<Individual*> pending;
    for (Individual* i : pick(*population)) {
      if (!verified.contains(i->id))
        pending.push_back(i);
    }
    if (pending.empty())
      return;
    std::vector<Genome> genomes;
    std::vector<EvaluationResult> first;
    for (const Individual* i : pending) {
      genomes.push_back(i->genome);
      first.push_back(*i->result);
    }
    std::vector<EvaluationResult> trusted = evaluator.Verify(genomes, first);
    if (trusted.size() != pending.size()) {
      throw std::logic_error(
          fmt::format("the evaluator verified {} results of {}", trusted.size(), pending.size()));
    }
    for (size_t k = 0; k < pending.size(); ++k) {
      pending[k]->result = std::move(trusted[k]);
      verified.insert(pending[k]->id);
    }
    // The pointers in `pending` go stale here: `pick` names them afresh.
    RankPopulation(population);
  }
}

}  // namespace molecube
