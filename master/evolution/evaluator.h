// Where fitness comes from, seen from the engine: a batch of genomes in,
// one result per genome out, in the same order. The service's evaluator
// ships them to workers over ZeroMQ; tests plug in fitness functions of
// their own. Results must be a function of the genome alone (determinism).
#pragma once

#include <span>
#include <vector>

#include "common/evaluation.h"
#include "common/genome.h"

namespace molecube {

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  virtual std::vector<EvaluationResult> Evaluate(std::span<const Genome> genomes) = 0;

  // For untrusted workers: the trusted result of each genome, given the
  // first one (whose `worker` says who produced it). The service evaluates
  // again elsewhere and arbitrates a mismatch; by default the first result
  // is trusted.
  virtual std::vector<EvaluationResult> Verify(std::span<const Genome> genomes,
                                               std::span<const EvaluationResult> first) {
    (void)genomes;
    return {first.begin(), first.end()};
  }
};

}  // namespace molecube
