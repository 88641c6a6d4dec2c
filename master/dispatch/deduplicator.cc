#include "master/dispatch/deduplicator.h"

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
  GenomeMap<int> distinct;
  std::vector<const Genome*> first_of;
  distinct_of_.reserve(genomes.size());
  for (const Genome& genome : genomes) {
    const size_t before = distinct.size();
    int& d = distinct[genome];
    if (distinct.size() == before) {
      ++twins_;
    } else {
      d = static_cast<int>(first_of.size());
      first_of.push_back(&genome);
    }
    distinct_of_.push_back(d);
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
  std::vector<EvaluationResult> results;
  results.reserve(distinct_of_.size());
  for (int d : distinct_of_)
    results.push_back(distinct[static_cast<size_t>(d)]);
  return results;
}

}  // namespace molecube
