// The MAP-Elites part of `molecube-master report` (docs/quality-diversity.md):
// the archive rebuilt from the stored batches, RUN_DIR/archive.csv (one row
// per cell, with its elite), RUN_DIR/qd.csv (coverage and QD score after
// each batch, also printed), and RUN_DIR/archive.png, a heatmap of the best
// fitness per cell over the first two axes (the best over the others).
#pragma once

#include <filesystem>

#include "master/evolution/archive.h"
#include "master/evolution/evolution.h"
#include "master/store/run_store.h"

namespace molecube {

// The archive over `grid`'s axes after batch (generation) `last` of the
// stored run, with the figures after every batch. `grid`: the run's own
// config for a MAP-Elites run, or another experiment's axes to bin a GA
// run's creatures the same way.
struct ArchiveHistory {
  Archive archive;
  std::vector<ArchiveFigures> per_batch;
};
ArchiveHistory ReplayArchiveHistory(const RunStore& store, int last, const ExperimentConfig& grid);

// Writes a replayed archive's archive.csv and qd.csv, prints the per-batch
// table and, with `plot`, draws archive.png with gnuplot; false when gnuplot
// failed.
bool WriteArchiveReport(const ArchiveHistory& history, const RunStore& store,
                        const ExperimentConfig& grid, const std::filesystem::path& dir, bool plot);

}  // namespace molecube
