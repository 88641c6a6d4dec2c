// MAP-Elites (Mouret and Clune, "Illuminating search spaces by mapping
// elites", 2015) over body descriptors, with the GA's operators: batch 0 is
// random creatures; batch b + 1 is population_size children of parents
// drawn uniformly from the archive's occupied cells after batch b, from the
// Rng stream (seed, b + 1) alone. Every evaluated batch is offered to the
// archive; the archive does not depend on the order of offers (archive.h),
// so a run is the same on any number of workers. With --verify-elites
// (EvolutionOptions::verify_kept) a result enters the archive only once
// verified: the stored batches hold the verified results, so the archive
// holds honest fitness and a resume replays it the same.
//
// Resumable without archive snapshots: the stored batches are the insertion
// log, and offering them again rebuilds the archive exactly.
#pragma once

#include <functional>

#include "master/evolution/archive.h"
#include "master/evolution/evaluator.h"
#include "master/evolution/evolution.h"
#include "master/evolution/experiment_config.h"

namespace molecube {

// The next batch, bred from the archive's elites (a random batch when the
// archive is empty: nothing was OK yet).
Population NextBatch(const Archive& archive, const ExperimentConfig& config, int generation);

// The archive after batches 0..last, from the stored batches.
Archive ReplayArchive(const ExperimentConfig& config, int last,
                      const std::function<Population(int generation)>& load_batch);

// The archive's figures for summary.json and the reports.
ArchiveFigures FiguresOf(const Archive& archive, const ExperimentConfig& config);
// The archive's elites, ranked best first (EvolutionOutcome::final_ranked).
Population RankedElites(const Archive& archive, int generation);

EvolutionOutcome RunMapElites(const ExperimentConfig& config, Evaluator& evaluator,
                              EvolutionOptions options);

}  // namespace molecube
