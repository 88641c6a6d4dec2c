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

// A pool with a liar in it, for --verify-elites: the honest fitness comes
// from `honest`, but the first result of every genome whose hash is odd
// comes from worker "liar", which adds 100 to an OK fitness. Verify
// answers as a run's queue does once it has arbitrated: the honest result.
class LyingEvaluator : public Evaluator {
 public:
  explicit LyingEvaluator(Evaluator& honest) : honest_(honest) {}
  std::vector<EvaluationResult> Evaluate(std::span<const Genome> genomes) override {
    std::vector<EvaluationResult> results = honest_.Evaluate(genomes);
    for (size_t i = 0; i < genomes.size(); ++i) {
      const bool lies = (GenomeHash(genomes[i]) & 1) != 0;
      results[i].worker = lies ? "liar" : "honest";
      if (lies && results[i].status == EvalStatus::kOk) {
        results[i].fitness += 100;
        ++lies_;
      }
    }
    return results;
  }
  std::vector<EvaluationResult> Verify(std::span<const Genome> genomes,
                                       std::span<const EvaluationResult> first) override {
    verified_ += static_cast<int>(genomes.size());
    ++rounds_;
    std::vector<EvaluationResult> trusted = honest_.Evaluate(genomes);
    for (size_t i = 0; i < genomes.size(); ++i) {
      if (!trusted[i].SameOutcome(first[i]))
        ++caught_;
      trusted[i].worker = "honest";
    }
    return trusted;
  }
  int lies() const { return lies_; }          // lies told
  int verified() const { return verified_; }  // results verified
  int caught() const { return caught_; }      // verified results that were lies
  int rounds() const { return rounds_; }

 private:
  Evaluator& honest_;
  int lies_ = 0;
  int verified_ = 0;
  int caught_ = 0;
  int rounds_ = 0;
};

}  // namespace molecube::testing
