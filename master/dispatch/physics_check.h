// The physics fingerprint: before a worker gets any of the run's tasks, it
// simulates a short fixed calibration set under the run's simulation
// config, and its results must equal the run's reference bit for bit (the
// first accepted worker's, stored in run.db, so a resumed run holds later
// workers to the same bits). A worker whose simulator differs (another
// libbullet, compiler or CPU path) would otherwise break the run's
// reproducibility silently; the build id does not catch a different
// library. docs/reliability.md, "Same physics on every worker".
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/evaluation.h"
#include "common/genome.h"
#include "common/sim_config.h"
#include "molecube/v1/wire.pb.h"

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

// A run's check: its calibration set, as tasks, and its reference once
// there is one. Pure logic; the worker pool sends the tasks, collects a
// worker's results and acts on the verdict.
class PhysicsCheck {
 public:
  // Calibration tasks have ids of their own, far above any batch's, so a
  // calibration result is never taken for a task's.
  static constexpr uint64_t kFirstTaskId = uint64_t{1} << 62;
  static bool IsCalibrationTask(uint64_t task_id) { return task_id >= kFirstTaskId; }

  explicit PhysicsCheck(const SimConfig& sim);
  // A stored reference (a resumed run): its calibration set is the run's.
  void set_reference(PhysicsReference reference);
  const std::optional<PhysicsReference>& reference() const { return reference_; }
  size_t size() const { return items_.size(); }
  // The calibration tasks, ids first_id + item, attempt 1 (first_id at
  // least kFirstTaskId; a campaign's runs take ranges one after another).
  void AddTasks(v1::TaskBatch* batch, uint64_t first_id = kFirstTaskId) const;

  enum class Verdict {
    kReference,  // the first worker's: it becomes the reference
    kSame,       // bit for bit the reference
    kOther,      // other physics: `difference` says how
  };
  struct Judgement {
    Verdict verdict;
    std::string difference;
  };
  // A worker's results, one per item in order.
  Judgement Judge(const std::vector<EvaluationResult>& results);

 private:
  void SetItems(std::vector<CalibrationItem> items);
  std::vector<CalibrationItem> items_;
  std::vector<v1::Genome> genomes_;  // the items' genomes as sent
  std::optional<PhysicsReference> reference_;
};

}  // namespace molecube
