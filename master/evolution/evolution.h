// The generation loop: evaluate what is new, rank, record, stop or breed.
// Network-free and physics-free; the master process drives it with an
// evaluator that uses workers, and saves each completed generation from the
// on_generation hook (the checkpoint).
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "master/evolution/evaluator.h"
#include "master/evolution/experiment_config.h"
#include "master/evolution/population.h"
#include "master/evolution/statistics.h"

namespace molecube {

// Evaluates the members of `population` without a result, ranks it, and
// returns its statistics. With `verify_kept`, every new result that ranks
// in the kept set is verified (Evaluator::Verify) before it may stay there,
// re-ranking until the kept set holds only verified results. A result count
// that differs from the batch size is a broken evaluator: std::logic_error.
GenerationStats CompleteGeneration(Population* population, const ExperimentConfig& config,
                                   Evaluator& evaluator, bool verify_kept = false);

enum class StopReason { kNotYet, kGenerations, kTargetFitness, kTimeLimit, kRequested };
const char* StopReasonName(StopReason reason);

// Whether the run ends after the generation `last` describes.
StopReason CheckStop(const ExperimentConfig& config, const GenerationStats& last, double elapsed_s);

struct EvolutionOptions {
  // Continue after this completed, ranked generation instead of starting
  // from a random generation 0.
  std::optional<Population> resume_from;
  // Wall time already spent before a resume, for stop.time_limit_s.
  double elapsed_before_s = 0.0;
  // Verify every result that enters the kept set (--verify-elites); with
  // MAP-Elites, every result that would enter the archive.
  bool verify_kept = false;
  // Called after every completed generation, before the next is bred;
  // returning false stops the run (StopReason::kRequested).
  std::function<bool(const Population& ranked, const GenerationStats& stats)> on_generation;
  // A stored generation by number: MAP-Elites replays every stored batch on
  // resume (map_elites.h).
  std::function<Population(int generation)> load_generation;
};

// A MAP-Elites archive's figures (summary.json).
struct ArchiveFigures {
  size_t cells = 0;
  size_t occupied = 0;
  double coverage = 0;  // occupied / cells
  double qd_score = 0;  // sum of (fitness - qd_offset) over occupied cells
  double qd_offset = 0;
  std::string digest;  // Archive::Digest
};

struct EvolutionOutcome {
  // The GA: the last generation, ranked. MAP-Elites: the archive's elites, ranked.
  Population final_ranked;
  GenerationStats last;
  StopReason reason = StopReason::kNotYet;
  std::optional<ArchiveFigures> archive;  // MAP-Elites only
};

// After a completed generation: why the run ends there, if it does, with
// the on_generation hook told first (it may stop the run). Every search
// algorithm's loop ends its generations through this.
StopReason AfterGeneration(const ExperimentConfig& config, const Population& ranked,
                           const GenerationStats& stats, double elapsed_s,
                           const EvolutionOptions& options);

// The loop of an algorithm whose generation g + 1 is made from the ranked
// generation g alone: generation 0 (InitialPopulation), or next(resumed),
// then complete, stop or next, until AfterGeneration ends it. The outcome's
// final_ranked is the last generation.
using NextPopulation = Population (*)(const Population& ranked, const ExperimentConfig& config);
EvolutionOutcome RunGenerations(const ExperimentConfig& config, Evaluator& evaluator,
                                EvolutionOptions options, NextPopulation next);

// The paper's GA: RunGenerations with NextGeneration (generation.h).
EvolutionOutcome RunEvolution(const ExperimentConfig& config, Evaluator& evaluator,
                              EvolutionOptions options = {});

}  // namespace molecube
