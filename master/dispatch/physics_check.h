// The physics fingerprint: before a worker gets any of the run's tasks, it
// simulates a short fixed calibration set under the run's simulation
// config, and its results must equal the run's reference bit for bit (the
// first accepted worker's, stored in run.db, so a resumed run holds later
// workers to the same bits). A worker whose simulator differs (another
// libbullet, compiler or CPU path) would otherwise break the run's
// reproducibility silently; the build id does not catch a different
// library. docs/reliability.md, "Same physics on every worker".
#pragma once

#include <span>
#include <string>
#include <vector>

#include "common/evaluation.h"
#include "common/genome.h"
#include "common/sim_config.h"

namespace molecube {

// One simulation of the calibration set.
struct CalibrationItem {
  Genome genome;
  int trial = 0;
};

// The calibration set for a run: a few random creatures of a fixed seed,
// within the run's limits and directive ranges (passive modules among
// them), each in the nominal trial and, when the run has trials, its last.
std::vector<CalibrationItem> CalibrationSet(const SimConfig& sim);

struct PhysicsReference {
  std::vector<CalibrationItem> items;
  std::vector<EvaluationResult> results;  // one per item; each names its worker
};

// "" when `got` (one result per item) has the reference's outcomes bit for
// bit; else every figure that differs, with both values in hex and decimal.
std::string PhysicsDifference(const PhysicsReference& reference,
                              std::span<const EvaluationResult> got);

}  // namespace molecube
