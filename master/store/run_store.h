// The run store: one SQLite database per run, RUN_DIR/run.db, in WAL mode
// while its master has it open, so reports can read while the master
// writes, and in DELETE mode once closed (one file, readable read-only
// anywhere). docs/run-store.md documents
// the schema. A generation is written in one transaction when it completes:
// that is the checkpoint a resume starts from. Not thread-safe.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "master/evolution/experiment_config.h"
#include "master/evolution/population.h"
#include "master/evolution/statistics.h"
#include "master/store/sqlite.h"
#include "molecube/v1/genome.pb.h"

namespace molecube {

// What a generation row holds beyond GenerationStats.
struct GenerationRecord {
  GenerationStats stats;
  double wall_seconds = 0;   // this generation, breeding to checkpoint
  int64_t simulations = 0;   // simulated for this generation
  int64_t requeued = 0;      // tasks re-dispatched during it
  int workers = 0;           // connected at its end
  std::string digest;        // PopulationDigest of the ranked generation
  double kept_spread = 0;    // mean TrialSpread over the kept set
  std::string completed_at;  // ISO 8601, UTC
};

// Each operator's figures summed over the generations (report's table, the
// dashboard's).
std::array<OperatorStats, kOperatorCount> OperatorTotals(
    const std::vector<GenerationRecord>& history);

// One trial's result, for the results saved mid-generation.
struct TrialRecord {
  const Genome* genome;  // may be null when `message` is given
  int trial;
  const EvaluationResult* result;
  // The genome's message, when at hand: stored as is, not encoded again.
  const v1::Genome* message = nullptr;
};
struct SavedTrialResult {
  Genome genome;
  int trial = 0;
  EvaluationResult result;
};

class RunStore {
 public:
  static std::string PathIn(const std::string& run_dir);  // RUN_DIR/run.db

  // A new run: creates run.db and records the run. Throws StoreError when
  // the run dir already holds a run.
  static std::unique_ptr<RunStore> Create(const std::string& run_dir,
                                          const ExperimentConfig& config,
                                          const std::string& run_id);
  // How much of the file Open checks: all of it (SQLite's quick_check,
  // which reads every page), or only that it is a run.db of a known schema,
  // for a reader that opens the file on every request and had it checked
  // whole once (the dashboard: serve checks each run dir when it starts).
  enum class Check { kWholeFile, kSchemaOnly };
  // An existing run, for resume (read-write) or a report (read-only).
  // Throws StoreError with a clear message for a missing, truncated or
  // corrupt database.
  static std::unique_ptr<RunStore> Open(const std::string& run_dir, bool read_only,
                                        Check check = Check::kWholeFile);
  // The physics version of the run in run_dir, read without changing the
  // file (1 for a schema before the stamps). Throws StoreError as Open does.
  static int PhysicsVersionOf(const std::string& run_dir);

  // The stored experiment (as it was run, overrides applied).
  const ExperimentConfig& config() const { return config_; }
  const std::string& run_id() const { return run_id_; }
  // When the run was made (ISO 8601, UTC): with the run dir's path, what
  // tells a run from another made later in the same place.
  const std::string& started_at() const { return started_at_; }
  // The physics version the run was made under (common/physics_version.h).
  int physics_version() const { return physics_version_; }

  // Records a changed stop criterion (a resumed run extended): the rest of
  // the config must equal the stored one (ResumeConflict).
  void UpdateStopCriteria(const ExperimentConfig& config);
  // The checkpoint: the ranked generation, its figures, its operator
  // table, one row per individual; all or nothing.
  void SaveGeneration(const Population& ranked, const GenerationRecord& record);
  // Called inside SaveGeneration's transaction, before the commit, with the
  // generation (MasterHooks::inside_checkpoint).
  void set_checkpoint_hook(std::function<void(int)> hook) { checkpoint_hook_ = std::move(hook); }

  // Trial results of the generation in progress, saved as they arrive so
  // that a crash loses none; the next checkpoint clears them. A resume
  // reuses them.
  void SaveResults(const std::vector<TrialRecord>& results);
  std::vector<SavedTrialResult> SavedResults() const;

  // Each trial's perturbation (PerturbationJson), in trial order.
  std::vector<std::string> TrialPerturbations() const;

  // A worker caught returning a result other workers contradict
  // (--verify-elites).
  void RecordSuspect(int generation, const std::string& worker, const std::string& detail);

  // The run's physics reference (master/dispatch/physics_check.h): the
  // calibration simulations of the first accepted worker, in order. Saved
  // once; empty until then.
  void SavePhysicsReference(const std::vector<TrialRecord>& items);
  std::vector<SavedTrialResult> PhysicsReference() const;
  // A worker admitted with other physics (--accept-any-physics): the run is
  // not reproducible from then on.
  void RecordOtherPhysics(const std::string& worker, const std::string& detail);
  std::vector<std::string> OtherPhysicsWorkers() const;

  // The last completed generation, if any.
  std::optional<int> LastGeneration() const;
  // A completed generation as the engine had it, ranked. Throws StoreError
  // when a row does not decode or does not match its recorded hash.
  Population LoadGeneration(int generation) const;
  std::vector<GenerationRecord> Generations() const;
  // What a status line needs of the generations, by one query whatever
  // their number (the dashboard asks on every event).
  struct GenerationsSummary {
    int count = 0;               // completed generations
    std::optional<double> best;  // the best fitness of any, if any was ok
    int last_workers = 0;        // workers connected at the last one's end
  };
  GenerationsSummary Summary() const;

  // One individual (its latest row) by id, for lineage queries.
  std::optional<Individual> FindIndividual(IndividualId id) const;
  // The trial results of an individual's row.
  std::vector<EvaluationResult> LoadTrials(int generation, int rank) const;

  Database& database() { return *db_; }

  ~RunStore();

 private:
  RunStore(std::unique_ptr<Database> db, const std::string& run_dir);
  void LoadRun();
  std::unique_ptr<Database> db_;
  std::string run_dir_;
  bool writer_ = false;  // made or opened for writing: left in DELETE mode when closed
  ExperimentConfig config_;
  std::string run_id_;
  std::string started_at_;
  int physics_version_ = 0;
  std::function<void(int)> checkpoint_hook_;
};

// "" when `requested` may resume a run stored with `stored`: equal but for
// the stop criteria, which may change (a run may be extended). Otherwise the
// differing fields, e.g. "population_size: 64 -> 96; rates.add_leaf: ...".
std::string ResumeConflict(const ExperimentConfig& stored, const ExperimentConfig& requested);

}  // namespace molecube
