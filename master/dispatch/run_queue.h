// One run's side of the worker pool (worker_pool.h), and its evaluator: a
// generation's genomes become one task per trial of each distinct genome
// not saved before a crash (deduplicator.h), submitted to the pool as a
// batch (batch.h); this thread waits for the results, hands them to the
// run's result sink as they come, and returns one aggregate per genome.
// A run of molecube-master and each run of a campaign have one, each on
// its own thread, while the pool's loop runs on another (Serve).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "common/trial_spec.h"
#include "master/dispatch/batch.h"
#include "master/dispatch/deduplicator.h"
#include "master/dispatch/worker_pool.h"
#include "master/evolution/evaluator.h"

namespace molecube {

class RunQueue : public Evaluator {
 public:
  // Run `run` of `pool` (WorkerPool::AddRun), whose genomes get `trials`.
  RunQueue(WorkerPool& pool, int run, const TrialSpec& trials);

  // One simulation's result: a trial of a genome.
  struct TrialResult {
    const Genome* genome;  // valid during the sink's call
    // The genome as the workers got it; it keeps its batch's messages alive
    // for a write that happens later, with no copy of the genome.
    std::shared_ptr<const v1::Genome> message;
    int trial;
    EvaluationResult result;
  };
  // Trial results as they arrive (every 250 ms, and at the end of each
  // batch), so a crash mid-generation loses at most the last 250 ms: the run
  // store keeps them. Called on this run's thread.
  using ResultSink = std::function<void(std::vector<TrialResult>)>;  // theirs to keep
  void set_result_sink(ResultSink sink) { result_sink_ = std::move(sink); }
  // Trial results saved before a crash: used instead of simulating. Must
  // outlive the queue's use of it.
  void set_saved_trials(const SavedTrials* saved) { saved_ = saved; }
  // The generation the next batches belong to (for the workers' logs).
  void set_generation(int generation) { pool_.set_generation(generation, run_); }

  // Throws Interrupted when the pool stops before the batch is done.
  std::vector<EvaluationResult> Evaluate(std::span<const Genome> genomes) override;
  // With --verify-elites: each trial of each genome again on a worker other
  // than the one that produced it in `first`, then more until two workers
  // agree; a worker whose result two others contradict gets a strike, and
  // after two the pool drops it and refuses it for the rest of the session
  // (in a campaign, for every run: strikes count whichever run found them).
  std::vector<EvaluationResult> Verify(std::span<const Genome> genomes,
                                       std::span<const EvaluationResult> first) override;
  // The strikes this run's verification gave since the last call, for its
  // run store.
  std::vector<SuspectEvent> TakeSuspectEvents() { return std::exchange(suspect_events_, {}); }

  // The pool's counters with this run's own; from any thread.
  DispatchTotals totals() const;
  int workers() const { return pool_.workers(); }
  std::vector<WorkerRow> worker_rows() const { return pool_.worker_rows(); }
  int run() const { return run_; }

 private:
  // Simulates the tasks, one result per task in their order; `excluded`
  // names, per task, the workers it must not go to. keep: hand results to
  // the result sink as they come.
  std::vector<EvaluationResult> RunBatch(const std::vector<TrialTask>& tasks,
                                         std::vector<std::vector<std::string>> excluded, bool keep);
  std::shared_ptr<Batch> MakeBatch(const std::vector<TrialTask>& tasks,
                                   std::vector<std::vector<std::string>> excluded) const;
  // The batch's results not given to the sink yet, taken.
  static std::vector<TrialResult> TakeFresh(const std::shared_ptr<Batch>& batch)
      MOLECUBE_REQUIRES(batch->mutex);

  WorkerPool& pool_;
  const int run_;
  const TrialSpec trials_;
  ResultSink result_sink_;
  const SavedTrials* saved_ = nullptr;
  // Its verification's strikes, not yet in its store, and the distinct
  // workers (their count read from any thread).
  std::vector<SuspectEvent> suspect_events_;
  std::set<std::string> suspect_workers_;
  std::atomic<int64_t> deduplicated_{0};
  std::atomic<int64_t> reused_{0};
  std::atomic<int64_t> verifications_{0};
  std::atomic<int64_t> suspects_{0};
};

}  // namespace molecube
