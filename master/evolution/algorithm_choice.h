// The search algorithm an experiment chose, with its settings
// (master/evolution/search.h has the seam): which kind by its name, and
// that kind's own settings struct.
#pragma once

#include "common/kind_choice.h"

namespace molecube {

struct AlgorithmSeam;
using AlgorithmChoice = KindChoice<AlgorithmSeam>;

// The paper's generational GA has no settings of its own: the experiment's
// population, kept fraction and rates are its.
struct GenerationalSpec {
  static constexpr const char* kKind = "GENERATIONAL";
  friend bool operator==(const GenerationalSpec&, const GenerationalSpec&) = default;
};

inline AlgorithmChoice DefaultAlgorithm() {
  return AlgorithmChoice::Of(GenerationalSpec{});
}

}  // namespace molecube
