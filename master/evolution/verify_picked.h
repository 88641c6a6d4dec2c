// --verify-elites on the engine's side: the results a search keeps (the
// GA's kept set, the MAP-Elites archive's new elites) are verified through
// the evaluator (Evaluator::Verify) round after round, since a corrected
// result can make room for one not verified yet. Pure: the evaluator
// re-evaluates and arbitrates; this only decides who is verified.
#pragma once

#include <functional>
#include <vector>

#include "master/evolution/evaluator.h"
#include "master/evolution/population.h"

namespace molecube {

// The members whose results matter, given the population as it stands
// (pointers into population->individuals).
using PickResults = std::function<std::vector<Individual*>(Population& population)>;

// Verifies the members `pick` names, each once, taking the evaluator's
// trusted result in place of the first; re-ranks the population after each
// round, and stops when `pick` names only verified members. A result count
// that differs from the request is a broken evaluator: std::logic_error.
void VerifyPicked(Population* population, Evaluator& evaluator, const PickResults& pick);

}  // namespace molecube
