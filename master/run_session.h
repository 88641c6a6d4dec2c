// One run dir's life inside a master: the experiment loaded and checked (or
// the stored one, to resume), its store, its queue to the worker pool (trial
// results kept as they come, those saved before a crash reused, the
// physics reference), a checkpoint into RUN_DIR/run.db after every
// generation, and summary.json at the end. molecube-master has one
// (experiment.cc); a campaign one per run (campaign_run.h), each
// evolving on its own thread. The store's writes happen on a StoreWriter's
// thread, and the pool's loop thread saves the physics reference, which
// is why the store sits behind a mutex.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/mutex.h"
#include "master/dispatch/run_queue.h"
#include "master/dispatch/worker_pool.h"
#include "master/evolution/evolution.h"
#include "master/evolution/experiment_config.h"
#include "master/experiment.h"
#include "master/store/run_store.h"
#include "master/store/store_writer.h"

namespace molecube {

// Where a run comes from: a config file with the command line's
// overrides, or the stored run to resume.
struct RunSource {
  std::string config_path;  // with resume optional: then it must match the stored one
  std::string run_dir;
  bool resume = false;
  std::optional<uint64_t> seed;
  std::optional<int> generations;
  std::optional<int> population;
};

// The config file with the overrides applied and the trials' seed resolved;
// throws InputError naming the file and what is wrong.
ExperimentConfig LoadRunConfig(const RunSource& source);

class RunSession {
 public:
  // Creates the run (the run dir must exist) or opens it to resume. Throws
  // InputError (bad config, conflicting resume) or StoreError.
  RunSession(const RunSource& source, MasterHooks hooks);

  const ExperimentConfig& config() const { return config_; }
  // Fixed when the store opens: read without the lock.
  const std::string& run_id() const MOLECUBE_NO_THREAD_SAFETY_ANALYSIS { return store_->run_id(); }
  const std::filesystem::path& run_dir() const { return run_dir_; }
  // The generation being evaluated (the next one once a checkpoint is in).
  int generation() const { return generation_; }
  // Generations done, this session and before it; from any thread.
  int generations_done() const { return generations_done_; }
  const std::vector<GenerationRecord>& history() const { return history_; }

  // The store's writer thread, for where the time goes.
  const StoreWriter& store_writer() const { return writer_; }

  // A resumed run that has met its stop criteria: writes the summary again
  // and says so; true means there is nothing to do.
  bool AlreadyComplete();

  // Ties the run to its slot in the pool (WorkerPool::AddRun), with a queue
  // of its own. Before any worker joins.
  void Attach(WorkerPool& pool, int slot);
  // The run's evaluator, once attached: its thread's way to the workers.
  RunQueue& queue() { return *queue_; }

  // What the evolution loop needs: the resume point, and a checkpoint after
  // every generation; `checkpointed` is then told (on this run's thread).
  using Checkpointed =
      std::function<void(const GenerationStats&, const GenerationRecord&, const DispatchTotals&)>;
  EvolutionOptions Settings(bool verify_kept, Checkpointed checkpointed);

  // summary.json, best.json and the closing log lines. `wall`: this
  // session's seconds.
  void Finish(const EvolutionOutcome& outcome, double wall);

 private:
  void KeepResults();
  void CheckPhysics();
  void Checkpoint(const Population& ranked, const GenerationStats& stats);
  std::function<Population(int)> LoadBatch() const;

  const std::filesystem::path run_dir_;
  const MasterHooks hooks_;
  // The store's writer thread, the pool's loop thread (the physics
  // reference) and the run's own thread (a resume's loads, the summary)
  // all use it: every call holds the mutex.
  mutable Mutex store_mutex_;
  std::unique_ptr<RunStore> store_ MOLECUBE_PT_GUARDED_BY(store_mutex_);
  // After store_: destroyed first, writing what is queued into the store.
  StoreWriter writer_;
  ExperimentConfig config_;
  std::optional<Population> resume_from_;
  std::vector<GenerationRecord> history_;
  SavedTrials saved_;
  WorkerPool* pool_ = nullptr;
  std::unique_ptr<RunQueue> queue_;
  int slot_ = 0;
  std::atomic<int> generation_{0};
  std::atomic<int> generations_done_{0};
  Checkpointed checkpointed_;
  std::chrono::steady_clock::time_point generation_start_;
  DispatchTotals before_;
};

// The wall seconds of the recorded generations.
double TotalWall(const std::vector<GenerationRecord>& history);

}  // namespace molecube
