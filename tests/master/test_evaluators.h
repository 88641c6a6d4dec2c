// Fitness functions of the tests' own, so the engine can be tested without
// physics: each is a pure function of the genome.
#pragma once

#include <set>

#include "common/hash.h"
#include "common/lattice.h"
#include "master/evolution/evaluator.h"

namespace molecube::testing {

// A pseudo-random fitness in [0, 10) derived from the genome hash, with
// about 1 in 16 UNSTABLE and 1 in 16 INVALID: exercises ranking and
// statistics the way a real population does.
class HashEvaluator : public Evaluator {
 public:
  std::vector<EvaluationResult> Evaluate(std::span<const Genome> genomes) override {
    std::vector<EvaluationResult> results;
    for (const Genome& g : genomes) {
      const uint64_t h = GenomeHash(g);
      EvaluationResult r;
      r.status = (h & 15) == 0   ? EvalStatus::kUnstable
                 : (h & 15) == 1 ? EvalStatus::kInvalid
                                 : EvalStatus::kOk;
      r.fitness = r.status == EvalStatus::kOk ? static_cast<double>(h >> 11) * 0x1.0p-53 * 10 : 0;
      r.reason = r.status == EvalStatus::kOk ? "" : "test";
      results.push_back(r);
      ++evaluated_;
    }
    return results;
  }
  int evaluated() const { return evaluated_; }

 private:
  int evaluated_ = 0;
};

// How well a body fills a target set of cells: +1 per module inside, -1 per
// module outside. The best possible fitness is the target's size.
class ShapeEvaluator : public Evaluator {
 public:
  explicit ShapeEvaluator(std::set<Cell> target) : target_(std::move(target)) {}
  std::vector<EvaluationResult> Evaluate(std::span<const Genome> genomes) override {
    std::vector<EvaluationResult> results;
    for (const Genome& g : genomes) {
      EvaluationResult r;
      r.status = EvalStatus::kOk;
      for (const Cell& c : ComputeCells(g, BuildTree(g)))
        r.fitness += target_.contains(c) ? 1 : -1;
      results.push_back(r);
    }
    return results;
  }

 private:
  std::set<Cell> target_;
};

}  // namespace molecube::testing
