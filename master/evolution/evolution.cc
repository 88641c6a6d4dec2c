#include "master/evolution/evolution.h"

#include <chrono>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "master/evolution/generation.h"
#include "master/evolution/selection.h"

namespace molecube {

namespace {

// Verifies the new results in the kept set until it holds only verified
// ones: a corrected result can fall out and let an unverified one in.
void VerifyKeptSet(Population* population, const ExperimentConfig& config, Evaluator& evaluator) {
  std::set<IndividualId> verified;
  const size_t kept = static_cast<size_t>(config.KeptCount());
  while (true) {
    std::vector<Individual*> pending;
    for (size_t rank = 0; rank < kept && rank < population->individuals.size(); ++rank) {
      Individual& i = population->individuals[rank];
      if (i.born == population->generation && !verified.contains(i.id))
        pending.push_back(&i);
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
    RankPopulation(population);
  }
}

// Evaluates the individuals without a result. Their genomes are lent to
// the evaluator, not copied (a generation's worth), and given back however
// Evaluate ends.
void EvaluateNew(Population* population, Evaluator& evaluator) {
  std::vector<Genome> batch;
  std::vector<Individual*> waiting;
  for (Individual& individual : population->individuals) {
    if (individual.result)
      continue;
    batch.push_back(std::move(individual.genome));
    waiting.push_back(&individual);
  }
  if (batch.empty())
    return;
  struct GiveBack {
    std::vector<Genome>& batch;
    const std::vector<Individual*>& waiting;
    ~GiveBack() {
      for (size_t i = 0; i < waiting.size(); ++i)
        waiting[i]->genome = std::move(batch[i]);
    }
  } give_back{batch, waiting};
  std::vector<EvaluationResult> results = evaluator.Evaluate(batch);
  if (results.size() != batch.size()) {
    throw std::logic_error(fmt::format("the evaluator returned {} results for {} genomes",
                                       results.size(), batch.size()));
  }
  for (size_t i = 0; i < results.size(); ++i)
    waiting[i]->result = std::move(results[i]);
}

}  // namespace

GenerationStats CompleteGeneration(Population* population, const ExperimentConfig& config,
                                   Evaluator& evaluator, bool verify_kept) {
  EvaluateNew(population, evaluator);
  RankPopulation(population);
  if (verify_kept)
    VerifyKeptSet(population, config, evaluator);
  return ComputeStats(*population, config);
}

const char* StopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::kNotYet:
      return "not_yet";
    case StopReason::kGenerations:
      return "generations";
    case StopReason::kTargetFitness:
      return "target_fitness";
    case StopReason::kTimeLimit:
      return "time_limit";
    case StopReason::kRequested:
      return "requested";
  }
  return "?";
}

StopReason CheckStop(const ExperimentConfig& config, const GenerationStats& last,
                     double elapsed_s) {
  if (config.stop.target_fitness && last.ok > 0 && last.best >= *config.stop.target_fitness) {
    return StopReason::kTargetFitness;
  }
  if (last.generation + 1 >= config.stop.generations)
    return StopReason::kGenerations;
  if (config.stop.time_limit_s > 0 && elapsed_s >= config.stop.time_limit_s) {
    return StopReason::kTimeLimit;
  }
  return StopReason::kNotYet;
}

StopReason AfterGeneration(const ExperimentConfig& config, const Population& ranked,
                           const GenerationStats& stats, double elapsed_s,
                           const EvolutionOptions& options) {
  const StopReason reason = CheckStop(config, stats, elapsed_s);
  if (options.on_generation && !options.on_generation(ranked, stats) &&
      reason == StopReason::kNotYet) {
    return StopReason::kRequested;
  }
  return reason;
}

EvolutionOutcome RunEvolution(const ExperimentConfig& config, Evaluator& evaluator,
                              EvolutionOptions options) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return options.elapsed_before_s +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  EvolutionOutcome outcome;
  Population population = options.resume_from ? NextGeneration(*options.resume_from, config)
                                              : InitialPopulation(config);
  while (true) {
    outcome.last = CompleteGeneration(&population, config, evaluator, options.verify_kept);
    outcome.reason = AfterGeneration(config, population, outcome.last, elapsed(), options);
    if (outcome.reason != StopReason::kNotYet)
      break;
    population = NextGeneration(population, config);
  }
  outcome.final_ranked = std::move(population);
  return outcome;
}

}  // namespace molecube
