#include "master/dispatch/deduplicator.h"

#include <algorithm>

#include "common/check.h"
#include "common/trials.h"

namespace molecube {

void SavedTrials::Add(const Genome& genome, int trial, EvaluationResult result) {
  by_genome_[genome].emplace_back(trial, std::move(result));
  ++count_;
}

std::optional<EvaluationResult> SavedTrials::Find(const Genome& genome, int trial) const {
  const auto* saved = by_genome_.Find(genome);
  if (!saved)
    return std::nullopt;
  for (const auto& [k, result] : *saved) {
    if (k == trial)
      return result;
  }
  return std::nullopt;
}

BatchPlan::BatchPlan(std::span<const Genome> genomes, const TrialSpec& trials,
                     const SavedTrials* saved)
    : trials_(trials) {
  // Twins found by sorting (hash, index) pairs: equal hashes side by side,
  // then compared genome by genome (a collision costs a comparison, never a
  // mixup), with no allocation per genome. A genome's representative is the
  // first of its twins in batch order.
  std::vector<std::pair<uint64_t, int>> by_hash;
  by_hash.reserve(genomes.size());
  for (size_t i = 0; i < genomes.size(); ++i)
    by_hash.emplace_back(GenomeHash(genomes[i]), static_cast<int>(i));
  std::sort(by_hash.begin(), by_hash.end());
  std::vector<int> representative(genomes.size());
  for (size_t run = 0; run < by_hash.size();) {
    size_t end = run;
    while (end < by_hash.size() && by_hash[end].first == by_hash[run].first)
      ++end;
    for (size_t i = run; i < end; ++i) {  // ascending index: earlier twins first
      const int g = by_hash[i].second;
      representative[static_cast<size_t>(g)] = g;
      for (size_t j = run; j < i; ++j) {
        const int earlier = by_hash[j].second;
        if (representative[static_cast<size_t>(earlier)] == earlier &&
            genomes[static_cast<size_t>(earlier)] == genomes[static_cast<size_t>(g)]) {
          representative[static_cast<size_t>(g)] = earlier;
          break;
        }
      }
    }
    run = end;
  }
  std::vector<const Genome*> first_of;
  distinct_of_.reserve(genomes.size());
  for (size_t i = 0; i < genomes.size(); ++i) {
    const int r = representative[i];
    if (r != static_cast<int>(i)) {
      ++twins_;
      distinct_of_.push_back(distinct_of_[static_cast<size_t>(r)]);
    } else {
      distinct_of_.push_back(static_cast<int>(first_of.size()));
      first_of.push_back(&genomes[i]);
    }
  }
  const size_t trial_count = static_cast<size_t>(trials.count);
  distinct_trials_.assign(first_of.size(), std::vector<EvaluationResult>(trial_count));
  for (size_t d = 0; d < first_of.size(); ++d) {
    for (size_t k = 0; k < trial_count; ++k) {
      if (saved) {
        if (std::optional<EvaluationResult> result =
                saved->Find(*first_of[d], static_cast<int>(k))) {
          distinct_trials_[d][k] = std::move(*result);
          ++reused_;
          continue;
        }
      }
      tasks_.push_back({first_of[d], static_cast<int>(k)});
      task_slot_.emplace_back(d, k);
    }
  }
}

std::vector<EvaluationResult> BatchPlan::Results(std::vector<EvaluationResult> fresh) && {
  MOLECUBE_CHECK(fresh.size() == tasks_.size(), "{} results for {} tasks", fresh.size(),
                 tasks_.size());
  for (size_t t = 0; t < fresh.size(); ++t) {
    distinct_trials_[task_slot_[t].first][task_slot_[t].second] = std::move(fresh[t]);
  }
  std::vector<EvaluationResult> distinct;
  distinct.reserve(distinct_trials_.size());
  for (std::vector<EvaluationResult>& t : distinct_trials_) {
    distinct.push_back(AggregateTrials(std::move(t), trials_));
  }
  // Each distinct result moves to its last twin and is copied to the others
  // (most genomes have no twin: a result holds its trials, a vector).
  std::vector<size_t> last_use(distinct.size());
  for (size_t i = 0; i < distinct_of_.size(); ++i)
    last_use[static_cast<size_t>(distinct_of_[i])] = i;
  std::vector<EvaluationResult> results;
  results.reserve(distinct_of_.size());
  for (size_t i = 0; i < distinct_of_.size(); ++i) {
    EvaluationResult& r = distinct[static_cast<size_t>(distinct_of_[i])];
    if (last_use[static_cast<size_t>(distinct_of_[i])] == i)
      results.push_back(std::move(r));
    else
      results.push_back(r);
  }
  return results;
}

}  // namespace molecube
