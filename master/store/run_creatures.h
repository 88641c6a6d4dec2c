// A run dir's creatures, read only: the one a user names by its rank in a
// generation, its individual id, or (MAP-Elites) its archive cell, with
// the sim config it was scored under. What molecube-view and other readers
// outside the master use instead of the store itself: opening a run this
// way never writes to it, and never takes its lock.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/genome.h"
#include "common/sim_config.h"
#include "master/evolution/population.h"

namespace molecube {

// Which creature of a run. At most one of id and cell; without either,
// rank (0: the best) of generation (default: the last complete one).
struct CreatureChoice {
  std::optional<int> generation;
  std::optional<int> rank;
  std::optional<uint64_t> id;
  std::string cell;  // MAP-Elites: the bins of one cell, one per axis ("3,2")
};

struct RunCreature {
  Individual individual;  // its genome and stored result (trials included)
  SimConfig sim;          // the run's
  int physics_version = 0;
  std::string label;  // "RUN_ID generation 19 rank 0 (id 1900003)", for titles and logs
};

// The chosen creature of the run in run_dir. Throws InputError when the
// choice names nothing in the run (with what it has: the ranks, the
// complete generations, the axes' bins), StoreError when run.db cannot be
// read.
RunCreature LoadRunCreature(const std::string& run_dir, const CreatureChoice& choice);

}  // namespace molecube
