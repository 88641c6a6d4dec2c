#include "master/dispatch/verification.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/check.h"
#include "common/hash.h"
#include "common/trials.h"

namespace molecube {

Verdict Arbitrate(std::span<const EvaluationResult> opinions) {
  Verdict verdict;
  for (size_t j = 1; j < opinions.size() && !verdict.agreed; ++j) {
    for (size_t i = 0; i < j; ++i) {
      if (opinions[i].SameOutcome(opinions[j])) {
        verdict.agreed = opinions[i];
        break;
      }
    }
  }
  if (!verdict.agreed)
    return verdict;
  for (size_t i = 0; i < opinions.size(); ++i) {
    if (!opinions[i].SameOutcome(*verdict.agreed))
      verdict.dissenters.push_back(i);
  }
  return verdict;
}

Verification::Verification(std::span<const Genome> genomes, std::span<const EvaluationResult> first)
    : genomes_(genomes) {
  MOLECUBE_CHECK(genomes.size() == first.size(), "{} results for {} genomes", first.size(),
                 genomes.size());
  for (size_t g = 0; g < genomes.size(); ++g) {
    const std::vector<EvaluationResult> own{first[g]};
    const std::vector<EvaluationResult>& trials = first[g].trials.empty() ? own : first[g].trials;
    for (size_t k = 0; k < trials.size(); ++k) {
      EvaluationResult opinion = trials[k];
      opinion.trials.clear();
      items_.push_back({g, static_cast<int>(k), {std::move(opinion)}, std::nullopt});
    }
  }
}

std::vector<Verification::Request> Verification::NextRound() {
  open_.clear();
  std::vector<Request> requests;
  if (rounds_ >= kMaxOpinions - 1)
    return requests;
  ++rounds_;
  for (size_t i = 0; i < items_.size(); ++i) {
    if (items_[i].agreed)
      continue;
    open_.push_back(i);
    std::vector<std::string> excluded;
    for (const EvaluationResult& r : items_[i].opinions)
      excluded.push_back(r.worker);
    requests.push_back({items_[i].genome, items_[i].trial, std::move(excluded)});
  }
  return requests;
}

std::vector<Verification::Strike> Verification::Record(std::span<const EvaluationResult> again) {
  MOLECUBE_CHECK(again.size() == open_.size(), "{} results for {} requests", again.size(),
                 open_.size());
  std::vector<Strike> strikes;
  for (size_t r = 0; r < open_.size(); ++r) {
    Item& item = items_[open_[r]];
    item.opinions.push_back(again[r]);
    Verdict verdict = Arbitrate(item.opinions);
    if (!verdict.agreed)
      continue;
    item.agreed = std::move(verdict.agreed);
    for (size_t d : verdict.dissenters) {
      const EvaluationResult& wrong = item.opinions[d];
      strikes.push_back(
          {wrong.worker,
           fmt::format(
               "fitness {} ({}) where workers {} and {} agree on {} ({}), genome {} trial {}",
               wrong.fitness, StatusName(wrong.status), item.agreed->worker, again[r].worker,
               item.agreed->fitness, StatusName(item.agreed->status),
               HashToHex(GenomeHash(genomes_[item.genome])), item.trial)});
    }
  }
  open_.clear();
  return strikes;
}

std::vector<EvaluationResult> Verification::Results(const TrialSpec& trials) const {
  std::vector<std::vector<EvaluationResult>> agreed(genomes_.size());
  std::vector<std::string> disagreement(genomes_.size());
  for (const Item& item : items_) {
    if (item.agreed) {
      agreed[item.genome].push_back(*item.agreed);
    } else if (disagreement[item.genome].empty()) {
      disagreement[item.genome] =
          fmt::format("workers disagree on trial {} of this genome", item.trial);
      spdlog::error("no two of {} workers agree on trial {} of genome {}: it is ranked as UNSTABLE",
                    item.opinions.size(), item.trial, HashToHex(GenomeHash(genomes_[item.genome])));
    }
  }
  std::vector<EvaluationResult> out;
  out.reserve(genomes_.size());
  for (size_t g = 0; g < genomes_.size(); ++g) {
    if (disagreement[g].empty()) {
      out.push_back(AggregateTrials(std::move(agreed[g]), trials));
      continue;
    }
    EvaluationResult r;
    r.status = EvalStatus::kUnstable;
    r.reason = disagreement[g];
    out.push_back(r);
  }
  return out;
}

}  // namespace molecube
