#include "master/dispatch/run_queue.h"

#include "common/check.h"
#include "common/proto_codec.h"
#include "master/dispatch/verification.h"

namespace molecube {

namespace {

// Results go to the run store this often, so a crash loses at most this much.
constexpr std::chrono::milliseconds kFlushInterval{250};

}  // namespace

RunQueue::RunQueue(WorkerPool& pool, int run, const TrialSpec& trials)
    : pool_(pool), run_(run), trials_(trials) {}

std::vector<EvaluationResult> RunQueue::Evaluate(std::span<const Genome> genomes) {
  BatchPlan plan(genomes, trials_, saved_);
  deduplicated_ += plan.twins();
  reused_ += plan.reused();
  std::vector<EvaluationResult> fresh = RunBatch(plan.tasks(), {}, static_cast<bool>(result_sink_));
  return std::move(plan).Results(std::move(fresh));
}

std::vector<EvaluationResult> RunQueue::Verify(std::span<const Genome> genomes,
                                               std::span<const EvaluationResult> first) {
  if (!pool_.options().verify_elites)
    return {first.begin(), first.end()};
  Verification verification(genomes, first);
  for (std::vector<Verification::Request> round = verification.NextRound(); !round.empty();
       round = verification.NextRound()) {
    std::vector<TrialTask> batch;
    std::vector<std::vector<std::string>> excluded;
    for (Verification::Request& request : round) {
      batch.push_back({&genomes[request.genome], request.trial});
      excluded.push_back(std::move(request.excluded));
    }
    const std::vector<EvaluationResult> again = RunBatch(batch, std::move(excluded), false);
    verifications_ += static_cast<int64_t>(again.size());
    std::vector<SuspectEvent> strikes;
    for (const Verification::Strike& strike : verification.Record(again)) {
      suspect_events_.push_back({strike.worker_id, strike.detail});
      suspect_workers_.insert(strike.worker_id);
      suspects_ = static_cast<int64_t>(suspect_workers_.size());
      strikes.push_back({strike.worker_id, strike.detail});
    }
    // The pool's loop bans, before it assigns the next round's tasks
    // (submitted after these).
    pool_.PostStrikes(std::move(strikes));
  }
  return verification.Results(trials_);
}

std::shared_ptr<Batch> RunQueue::MakeBatch(const std::vector<TrialTask>& tasks,
                                           std::vector<std::vector<std::string>> excluded) const {
  auto batch = std::make_shared<Batch>();
  batch->run = run_;
  batch->tasks = tasks;
  batch->excluded = std::move(excluded);
  batch->genome_of.reserve(tasks.size());
  for (size_t t = 0; t < tasks.size(); ++t) {
    if (t == 0 || tasks[t].genome != tasks[t - 1].genome) {
      v1::Genome* proto = google::protobuf::Arena::CreateMessage<v1::Genome>(&batch->arena);
      GenomeToProto(*tasks[t].genome, proto);
      batch->genomes.push_back(proto);
    }
    batch->genome_of.push_back(batch->genomes.size() - 1);
  }
  MutexLock lock(batch->mutex);
  batch->results.assign(tasks.size(), std::nullopt);
  return batch;
}

std::vector<EvaluationResult> RunQueue::RunBatch(const std::vector<TrialTask>& tasks,
                                                 std::vector<std::vector<std::string>> excluded,
                                                 bool keep) {
  std::shared_ptr<Batch> batch = MakeBatch(tasks, std::move(excluded));
  pool_.Submit(batch);
  MutexLock lock(batch->mutex);
  while (!batch->complete() && !batch->abandoned) {
    batch->changed.WaitUntil(lock, std::chrono::steady_clock::now() + kFlushInterval);
    if (!keep)
      continue;
    std::vector<TrialResult> fresh = TakeFresh(batch);
    if (fresh.empty())
      continue;
    // The sink writes to disk: not while the pool's loop waits for the lock.
    lock.Unlock();
    result_sink_(std::move(fresh));
    lock.Lock();
  }
  if (!batch->complete())
    throw Interrupted();
  std::vector<TrialResult> fresh = keep ? TakeFresh(batch) : std::vector<TrialResult>{};
  std::vector<EvaluationResult> results;
  results.reserve(tasks.size());
  for (size_t t = 0; t < batch->results.size(); ++t) {
    MOLECUBE_CHECK(batch->results[t].has_value(), "task {} of the batch has no result", t);
    results.push_back(std::move(*batch->results[t]));  // `fresh` has its copies
  }
  lock.Unlock();  // complete: the pool is done with it
  if (!fresh.empty())
    result_sink_(std::move(fresh));
  return results;
}

std::vector<RunQueue::TrialResult> RunQueue::TakeFresh(const std::shared_ptr<Batch>& batch) {
  std::vector<TrialResult> fresh;
  fresh.reserve(batch->fresh.size());
  for (size_t t : batch->fresh) {
    // Shares the batch (and its arena) with whoever keeps the message.
    std::shared_ptr<const v1::Genome> message(batch, batch->genomes[batch->genome_of[t]]);
    fresh.push_back(
        {batch->tasks[t].genome, std::move(message), batch->tasks[t].trial, *batch->results[t]});
  }
  batch->fresh.clear();
  return fresh;
}

DispatchTotals RunQueue::totals() const {
  DispatchTotals t = pool_.totals(run_);
  t.deduplicated = deduplicated_;
  t.reused = reused_;
  t.verifications = verifications_;
  t.suspects = suspects_;
  return t;
}

}  // namespace molecube
