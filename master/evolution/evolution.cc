#include "master/evolution/evolution.h"

#include <chrono>
#include <stdexcept>

#include <fmt/format.h>

#include "master/evolution/generation.h"
#include "master/evolution/selection.h"
#include "master/evolution/verify_picked.h"

namespace molecube {

namespace {

// The kept set's results of this generation (the older ones were verified
// when they were new).
std::vector<Individual*> NewInKeptSet(Population& population, const ExperimentConfig& config) {
  std::vector<Individual*> picked;
  const size_t kept = static_cast<size_t>(config.KeptCount());
  for (size_t rank = 0; rank < kept && rank < population.individuals.size(); ++rank) {
    Individual& i = population.individuals[rank];
    if (i.born == population.generation)
      picked.push_back(&i);
  }
  return picked;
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
  if (verify_kept) {
    VerifyPicked(population, evaluator, [&config](Population& p) {
      return NewInKeptSet(p, config);
    });
  }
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
  return RunGenerations(config, evaluator, std::move(options), NextGeneration);
}

EvolutionOutcome RunGenerations(const ExperimentConfig& config, Evaluator& evaluator,
                                EvolutionOptions options, NextPopulation next) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return options.elapsed_before_s +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  EvolutionOutcome outcome;
  Population population =
      options.resume_from ? next(*options.resume_from, config) : InitialPopulation(config);
  while (true) {
    outcome.last = CompleteGeneration(&population, config, evaluator, options.verify_kept);
    outcome.reason = AfterGeneration(config, population, outcome.last, elapsed(), options);
    if (outcome.reason != StopReason::kNotYet)
      break;
    population = next(population, config);
  }
  outcome.final_ranked = std::move(population);
  return outcome;
}

}  // namespace molecube
