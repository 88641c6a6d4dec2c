// Fitness is a function of the genome and the trial, so a simulation is
// never run twice for the same pair: twins within a batch share one set of
// simulations, and trial results saved before a crash are reused on resume.
// Both look genomes up the same way (GenomeMap: by hash, then equality).
// Pure logic, no transport.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "common/evaluation.h"
#include "common/genome.h"
#include "common/hash.h"
#include "common/trial_spec.h"

namespace molecube {

// Values keyed by genome. A hash collision costs a comparison, never a mixup.
template <typename Value>
class GenomeMap {
 public:
  Value* Find(const Genome& genome) {
    auto it = buckets_.find(GenomeHash(genome));
    if (it == buckets_.end())
      return nullptr;
    for (auto& [key, value] : it->second) {
      if (key == genome)
        return &value;
    }
    return nullptr;
  }
  const Value* Find(const Genome& genome) const {
    return const_cast<GenomeMap*>(this)->Find(genome);
  }
  // The value of `genome`, default-made if it had none.
  Value& operator[](const Genome& genome) {
    if (Value* found = Find(genome))
      return *found;
    ++size_;
    return buckets_[GenomeHash(genome)].emplace_back(genome, Value{}).second;
  }
  size_t size() const { return size_; }

 private:
  std::unordered_map<uint64_t, std::vector<std::pair<Genome, Value>>> buckets_;
  size_t size_ = 0;
};

// One simulation: a trial of a genome.
struct TrialTask {
  const Genome* genome;
  int trial;
};

// Trial results saved before an interruption (run store), found by genome
// and trial on resume.
class SavedTrials {
 public:
  void Add(const Genome& genome, int trial, EvaluationResult result);
  std::optional<EvaluationResult> Find(const Genome& genome, int trial) const;
  size_t size() const { return count_; }

 private:
  GenomeMap<std::vector<std::pair<int, EvaluationResult>>> by_genome_;
  size_t count_ = 0;
};

// A batch of genomes as simulations: one task per trial of each distinct
// genome, less those already saved; then each genome's result from its
// trials' (the aggregate of SimConfig::trials).
class BatchPlan {
 public:
  BatchPlan(std::span<const Genome> genomes, const TrialSpec& trials, const SavedTrials* saved);

  // What must be simulated, grouped by genome, trials in order.
  const std::vector<TrialTask>& tasks() const { return tasks_; }
  int twins() const { return twins_; }    // genomes that share a twin's simulations
  int reused() const { return reused_; }  // trials taken from `saved`
  // One result per genome of the batch, from one result per task.
  std::vector<EvaluationResult> Results(std::vector<EvaluationResult> fresh) &&;

 private:
  TrialSpec trials_;
  std::vector<int> distinct_of_;  // per genome: its distinct genome
  std::vector<std::vector<EvaluationResult>> distinct_trials_;
  std::vector<TrialTask> tasks_;
  std::vector<std::pair<size_t, size_t>> task_slot_;  // per task: (distinct genome, trial)
  int twins_ = 0;
  int reused_ = 0;
};

}  // namespace molecube
