#include "master/dispatch/dispatcher.h"

#include <atomic>
#include <cmath>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include "common/check.h"
#include "common/hash.h"
#include "common/proto_codec.h"
#include "common/wire.h"
#include "master/dispatch/verification.h"

namespace molecube {

namespace {

using std::chrono::milliseconds;

// Large credits are served in several frames, each well under the size limit.
constexpr int kMaxTasksPerFrame = 128;
constexpr milliseconds kTickInterval{100};
constexpr milliseconds kProgressInterval{250};
// Results go to the run store this often, so a crash loses at most this much.
constexpr milliseconds kFlushInterval{250};

double Seconds(SteadyTime::duration d) {
  return std::chrono::duration<double>(d).count();
}

}  // namespace

Dispatcher::Run::Run(Dispatcher& dispatcher, int index, std::string id, const SimConfig& sim)
    : run_id(std::move(id)),
      sim_proto(SimConfigToProto(sim)),
      sim_hash(SimConfigHash(sim_proto)),
      trials(sim.trials),
      physics(sim),
      evaluator(dispatcher, index) {}

Dispatcher::Dispatcher(DispatchOptions options, const SimConfig& sim,
                       std::unique_ptr<Transport> transport, const Clock& clock)
    : options_(std::move(options)),
      transport_(std::move(transport)),
      clock_(clock),
      scheduler_(options_.scheduler),
      wake_fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (options_.stop != nullptr)
    options_.stop->set_wake_fd(wake_fd_);
  AddRun(options_.run_id, sim);
  Refresh();
}

int Dispatcher::AddRun(const std::string& run_id, const SimConfig& sim) {
  MOLECUBE_CHECK(peers_.empty(), "a run joins the dispatcher before its workers do");
  const int index = static_cast<int>(runs_.size());
  runs_.push_back(std::make_unique<Run>(*this, index, run_id, sim));
  calibration_items_ += runs_.back()->physics.size();
  return index;
}

void Dispatcher::set_physics_reference(PhysicsReference reference, int run) {
  Run& r = *runs_.at(run);
  calibration_items_ -= r.physics.size();
  r.physics.set_reference(std::move(reference));
  calibration_items_ += r.physics.size();
}

Dispatcher::~Dispatcher() {
  if (options_.stop != nullptr)
    options_.stop->set_wake_fd(-1);
  close(wake_fd_);
}

void Dispatcher::Wake() {
  WakeFd(wake_fd_);
}

void Dispatcher::StartLocalWorkers(int count, const LocalWorkerSpec& spec) {
  if (count <= 0)
    return;
  std::vector<std::string> arguments{"--connect",        transport_->endpoint(),
                                     "--threads",        std::to_string(spec.threads),
                                     "--master-timeout", "30",
                                     "--log-level",      spec.log_level};
  arguments.insert(arguments.end(), spec.extra_arguments.begin(), spec.extra_arguments.end());
  local_ = std::make_unique<LocalWorkers>(
      spec.executable.empty() ? SiblingExecutable("molecube-worker") : spec.executable,
      std::move(arguments), count);
  spdlog::info("started {} local worker(s) of {} thread(s)", count, spec.threads);
}

std::vector<EvaluationResult> Dispatcher::Evaluate(std::span<const Genome> genomes) {
  return EvaluateRun(0, genomes);
}

std::vector<EvaluationResult> Dispatcher::EvaluateRun(int run, std::span<const Genome> genomes) {
  Run& r = *runs_.at(run);
  BatchPlan plan(genomes, r.trials, r.saved);
  r.deduplicated += plan.twins();
  r.reused += plan.reused();
  std::vector<EvaluationResult> fresh =
      RunBatch(run, plan.tasks(), {}, static_cast<bool>(r.result_sink));
  return std::move(plan).Results(std::move(fresh));
}

void Dispatcher::Flush(const std::shared_ptr<Batch>& owner, std::unique_lock<std::mutex>& lock) {
  Batch& batch = *owner;
  if (batch.fresh.empty())
    return;
  std::vector<TrialResult> fresh;
  fresh.reserve(batch.fresh.size());
  for (size_t t : batch.fresh) {
    // Shares the batch (and its arena) with whoever keeps the message.
    std::shared_ptr<const v1::Genome> message(owner, batch.genomes[batch.genome_of[t]]);
    fresh.push_back(
        {batch.tasks[t].genome, std::move(message), batch.tasks[t].trial, *batch.results[t]});
  }
  batch.fresh.clear();
  // The sink writes to disk: not while the loop waits for the lock.
  lock.unlock();
  runs_[static_cast<size_t>(batch.run)]->result_sink(std::move(fresh));
  lock.lock();
}

std::vector<EvaluationResult> Dispatcher::RunBatch(int run, const std::vector<TrialTask>& tasks,
                                                   std::vector<std::vector<std::string>> excluded,
                                                   bool keep) {
  auto batch = std::make_shared<Batch>();
  batch->run = run;
  batch->generation = runs_.at(run)->generation;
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
  batch->results.assign(tasks.size(), std::nullopt);
  if (abandoned_)
    throw Interrupted();
  Submit(batch);

  std::unique_lock lock(results_mutex_);
  if (served_) {
    // A campaign's run: Serve's thread runs the loop; this one keeps the
    // results as they come and waits for the last.
    while (!batch->complete() && !abandoned_) {
      results_cv_.wait_for(lock, kFlushInterval, [&] {
        return batch->complete() || abandoned_;
      });
      if (keep)
        Flush(batch, lock);
    }
    if (!batch->complete())
      throw Interrupted();
  } else {
    lock.unlock();
    SteadyTime last_flush = clock_.Now();
    last_result_ = last_flush;
    last_progress_ = last_flush;
    while (!batch->complete()) {
      Step();
      if (keep && clock_.Now() - last_flush >= kFlushInterval) {
        lock.lock();
        Flush(batch, lock);
        lock.unlock();
        last_flush = clock_.Now();
      }
    }
    lock.lock();
  }
  if (keep)
    Flush(batch, lock);
  std::vector<EvaluationResult> results;
  results.reserve(tasks.size());
  for (size_t t = 0; t < batch->results.size(); ++t) {
    MOLECUBE_CHECK(batch->results[t].has_value(), "task {} of the batch has no result", t);
    results.push_back(std::move(*batch->results[t]));
  }
  return results;
}

void Dispatcher::Submit(std::shared_ptr<Batch> batch) {
  {
    std::lock_guard lock(inbox_mutex_);
    inbox_.push_back(std::move(batch));
  }
  Wake();
}

void Dispatcher::TakeSubmissions() {
  // Strikes first: a run posts them before it submits the next round.
  TakeStrikes();
  std::vector<std::shared_ptr<Batch>> taken;
  {
    std::lock_guard lock(inbox_mutex_);
    taken.swap(inbox_);
  }
  const SteadyTime now = clock_.Now();
  for (std::shared_ptr<Batch>& batch : taken) {
    const int count = static_cast<int>(batch->tasks.size());
    batch->first_id = next_task_id_;
    batch->start = now;
    next_task_id_ += static_cast<uint64_t>(count);
    scheduler_.Add(batch->first_id, count, std::move(batch->excluded));
    if (count == 0) {  // nothing to simulate: done already
      results_cv_.notify_all();
      continue;
    }
    open_[batch->first_id] = std::move(batch);
  }
}

void Dispatcher::TakeStrikes() {
  std::vector<SuspectEvent> strikes;
  {
    std::lock_guard lock(inbox_mutex_);
    strikes.swap(strike_inbox_);
  }
  for (const SuspectEvent& strike : strikes)
    Suspect(strike.worker_id, strike.detail);
}

Dispatcher::Batch* Dispatcher::BatchOf(uint64_t task_id) {
  auto it = open_.upper_bound(task_id);
  if (it == open_.begin())
    return nullptr;
  --it;
  Batch* batch = it->second.get();
  return task_id - batch->first_id < batch->tasks.size() ? batch : nullptr;
}

void Dispatcher::FailAll() {
  {
    std::lock_guard lock(inbox_mutex_);
    inbox_.clear();  // their waiters see abandoned_
  }
  std::lock_guard lock(results_mutex_);
  abandoned_ = true;
  results_cv_.notify_all();
}

void Dispatcher::Serve(const std::function<bool()>& until) {
  served_ = true;
  last_result_ = last_progress_ = clock_.Now();
  try {
    while (!until())
      Step();
    // A run's last strikes come after its last batch: logged and banned too.
    TakeStrikes();
    Refresh();
  } catch (...) {
    FailAll();
    throw;
  }
}

void Dispatcher::Step() {
  if (options_.stop != nullptr && options_.stop->requested())
    throw Interrupted();
  if (!transport_->healthy())
    throw std::runtime_error("the CURVE authentication handler failed; stopping the run");
  TakeSubmissions();
  SendAssignments();
  Poll(milliseconds(20));
  Tick();
  const SteadyTime now = clock_.Now();
  if (simulations_ != last_simulations_ || open_.empty()) {
    last_simulations_ = simulations_;
    last_result_ = now;
  } else if (now - last_result_ > std::chrono::seconds(30)) {
    spdlog::warn(
        "no result for 30 s: {} task(s) open, {} worker(s) connected{}", scheduler_.open_count(),
        scheduler_.distinct_workers(),
        options_.verify_elites ? " (verification needs a worker other than the first)" : "");
    last_result_ = now;
  }
  ReportProgress();
  Refresh();
}

void Dispatcher::Refresh() {
  DispatchTotals t;
  t.scheduler = scheduler_.counters();
  t.transport = transport_->counters();
  t.local_restarts = local_ ? local_->restarts() : 0;
  t.calibrations = calibrations_;
  t.other_physics_refused = other_physics_refused_;
  t.other_physics_admitted = other_physics_admitted_;
  connected_ = scheduler_.worker_count();
  std::lock_guard lock(refresh_mutex_);
  pool_ = t;
}

void Dispatcher::ReportProgress() {
  const SteadyTime now = clock_.Now();
  if (!progress_ || open_.empty() || now - last_progress_ < kProgressInterval)
    return;
  last_progress_ = now;
  // Over the open batches (one, but in a campaign).
  int done = 0, total = 0;
  SteadyTime start = now;
  for (const auto& [id, batch] : open_) {
    done += batch->done;
    total += static_cast<int>(batch->tasks.size());
    start = std::min(start, batch->start);
  }
  const double elapsed = Seconds(now - start);
  progress_({done, total, elapsed > 0 ? done / elapsed : 0.0, scheduler_.worker_count()});
}

std::vector<EvaluationResult> Dispatcher::Verify(std::span<const Genome> genomes,
                                                 std::span<const EvaluationResult> first) {
  return VerifyRun(0, genomes, first);
}

std::vector<EvaluationResult> Dispatcher::VerifyRun(int run, std::span<const Genome> genomes,
                                                    std::span<const EvaluationResult> first) {
  if (!options_.verify_elites)
    return {first.begin(), first.end()};
  Run& r = *runs_.at(run);
  Verification verification(genomes, first);
  for (std::vector<Verification::Request> round = verification.NextRound(); !round.empty();
       round = verification.NextRound()) {
    std::vector<TrialTask> batch;
    std::vector<std::vector<std::string>> excluded;
    for (Verification::Request& request : round) {
      batch.push_back({&genomes[request.genome], request.trial});
      excluded.push_back(std::move(request.excluded));
    }
    const std::vector<EvaluationResult> again = RunBatch(run, batch, std::move(excluded), false);
    r.verifications += static_cast<int64_t>(again.size());
    for (const Verification::Strike& strike : verification.Record(again)) {
      r.suspect_events.push_back({strike.worker_id, strike.detail});
      r.suspect_workers.insert(strike.worker_id);
      r.suspects = static_cast<int64_t>(r.suspect_workers.size());
      if (served_) {
        // This is the run's thread: the loop's own thread bans, before it
        // assigns the next round's tasks (submitted after this).
        std::lock_guard lock(inbox_mutex_);
        strike_inbox_.push_back({strike.worker_id, strike.detail});
      } else {
        Suspect(strike.worker_id, strike.detail);
      }
    }
  }
  if (!served_)
    Refresh();  // the strikes, for totals()
  return verification.Results(r.trials);
}

void Dispatcher::Poll(milliseconds timeout) {
  transport_->Wait(timeout, wake_fd_);
  uint64_t drained;
  (void)!read(wake_fd_, &drained, sizeof drained);
  // Bounded, so heartbeats and deadlines are served under any load.
  for (int i = 0; i < 10000; ++i) {
    std::optional<Transport::Incoming> in = transport_->Receive();
    if (!in)
      break;
    Handle(*in);
  }
}

void Dispatcher::SendError(const WorkerKey& peer, v1::Error::Code code, const std::string& reason) {
  v1::Envelope envelope;
  envelope.mutable_error()->set_code(code);
  envelope.mutable_error()->set_reason(reason);
  transport_->Send(peer, envelope);
}

void Dispatcher::Handle(const Transport::Incoming& in) {
  const WorkerKey& peer = in.peer;
  const v1::Envelope& e = in.envelope;
  PeerRegistry::Peer* known = peers_.Find(peer);
  if (known)
    known->last_heard = clock_.Now();
  switch (e.body_case()) {
    case v1::Envelope::kHello:
      OnHello(peer, e.hello());
      return;
    case v1::Envelope::kResultBatch:
      // Results count whoever brings them: matched by task and attempt.
      OnResults(peer, e.result_batch());
      if (!known)
        SendError(peer, v1::Error::UNKNOWN_WORKER, "say hello first");
      return;
    case v1::Envelope::kWorkRequest:
      if (!known) {
        SendError(peer, v1::Error::UNKNOWN_WORKER, "say hello first");
      } else {
        const int credit =
            static_cast<int>(std::min<uint32_t>(e.work_request().credit(), 1u << 20));
        if (known->admitted) {
          scheduler_.Grant(peer, credit);
        } else {
          known->pending_credit += credit;
        }
      }
      return;
    case v1::Envelope::kHeartbeat:
      if (!known)
        SendError(peer, v1::Error::UNKNOWN_WORKER, "say hello first");
      return;
    case v1::Envelope::kShutdown:
      OnGoodbye(peer, e.shutdown());
      return;
    case v1::Envelope::kError:
      spdlog::warn("worker {} reports: {}", known ? known->worker_id : PeerName(peer),
                   e.error().reason());
      if (e.error().code() == v1::Error::UNKNOWN_SIM_CONFIG && known) {
        known->sim_configs_sent.clear();
      }
      return;
    default:
      spdlog::warn("dropped a message a worker does not send (body {}) from peer {}",
                   static_cast<int>(e.body_case()), PeerName(peer));
      SendError(peer, v1::Error::BAD_MESSAGE, "workers do not send this message");
      return;
  }
}

void Dispatcher::OnResults(const WorkerKey& peer, const v1::ResultBatch& batch) {
  const SteadyTime now = clock_.Now();
  for (const v1::TaskResult& r : batch.results()) {
    if (PhysicsCheck::IsCalibrationTask(r.task_id())) {
      OnCalibrationResult(peer, r);
      continue;
    }
    switch (scheduler_.OnResult(peer, r.task_id(), r.attempt(), now)) {
      case Scheduler::ResultFate::kAccepted: {
        EvaluationResult result = ResultFromProto(r.result());
        // Who produced it, as far as the master knows: the connection's worker.
        if (const PeerRegistry::Peer* known = peers_.Find(peer)) {
          result.worker = known->worker_id;
          tally_.Done(known->worker_id);
        }
        if (result.status == EvalStatus::kOk && !std::isfinite(result.fitness)) {
          result.status = EvalStatus::kUnstable;
          result.reason = "the worker returned a non-finite fitness";
        }
        if (result.status != EvalStatus::kOk && result.status != EvalStatus::kUnstable &&
            result.status != EvalStatus::kInvalid) {
          result.status = EvalStatus::kInvalid;
          result.reason = "the worker returned no status";
        }
        Batch* owner = BatchOf(r.task_id());
        MOLECUBE_CHECK(owner != nullptr, "accepted task {} belongs to no open batch", r.task_id());
        ++simulations_;
        ++runs_[static_cast<size_t>(owner->run)]->simulations;
        const size_t t = r.task_id() - owner->first_id;
        std::lock_guard lock(results_mutex_);
        owner->results[t] = std::move(result);
        owner->fresh.push_back(t);
        if (++owner->done == static_cast<int>(owner->tasks.size())) {
          results_cv_.notify_all();
          open_.erase(owner->first_id);  // the waiter holds it still
        }
        break;
      }
      case Scheduler::ResultFate::kDuplicate:
        spdlog::debug("dropped a late or duplicate result for task {} attempt {}", r.task_id(),
                      r.attempt());
        break;
      case Scheduler::ResultFate::kUnknown:
        spdlog::warn(
            "dropped a result for task {} attempt {} from peer {}: no such task in this "
            "generation",
            r.task_id(), r.attempt(), PeerName(peer));
        break;
    }
  }
}

void Dispatcher::SendAssignments() {
  for (Scheduler::Assignment& a : scheduler_.Assign(clock_.Now())) {
    PeerRegistry::Peer& peer = *peers_.Find(a.worker);
    // One frame per run of consecutive tasks of a batch, each at most
    // kMaxTasksPerFrame (a campaign's assignment may span batches).
    for (size_t begin = 0; begin < a.tasks.size();) {
      const Batch& owner = *BatchOf(a.tasks[begin].first);
      const Run& run = *runs_[static_cast<size_t>(owner.run)];
      // The frame's messages live on an arena, and its tasks point at the
      // batch's genome messages instead of copying them: a generation is
      // sent without a per-task allocation.
      google::protobuf::Arena arena;
      auto* envelope = google::protobuf::Arena::CreateMessage<v1::Envelope>(&arena);
      v1::TaskBatch* batch = envelope->mutable_task_batch();
      batch->set_run_id(run.run_id);
      batch->set_generation(static_cast<uint32_t>(owner.generation));
      batch->set_sim_config_hash(run.sim_hash);
      if (!peer.sim_configs_sent.contains(run.sim_hash))
        *batch->mutable_sim_config() = run.sim_proto;
      size_t end = begin;
      for (; end < a.tasks.size() && end - begin < kMaxTasksPerFrame; ++end) {
        const uint64_t id = a.tasks[end].first;
        if (id < owner.first_id || id - owner.first_id >= owner.tasks.size())
          break;  // the next batch's
        const size_t t = id - owner.first_id;
        v1::Task* task = batch->add_tasks();
        task->set_task_id(id);
        task->set_attempt(a.tasks[end].second);
        task->unsafe_arena_set_allocated_genome(owner.genomes[owner.genome_of[t]]);
        task->set_trial(static_cast<uint32_t>(owner.tasks[t].trial));
      }
      const bool sent = transport_->Send(a.worker, *envelope);
      // The genomes stay the batch's.
      for (v1::Task& task : *batch->mutable_tasks())
        (void)task.unsafe_arena_release_genome();
      if (!sent) {
        Forget(a.worker, "unreachable");
        break;
      }
      peer.sim_configs_sent.insert(run.sim_hash);
      begin = end;
    }
  }
}

void Dispatcher::Tick() {
  const SteadyTime now = clock_.Now();
  if (now - last_heartbeat_ >= options_.heartbeat) {
    last_heartbeat_ = now;
    v1::Envelope heartbeat;
    heartbeat.mutable_heartbeat();
    std::vector<WorkerKey> unreachable;
    for (const auto& [key, peer] : peers_.peers()) {
      if (!transport_->Send(key, heartbeat))
        unreachable.push_back(key);
    }
    for (const WorkerKey& key : unreachable)
      Forget(key, "unreachable");
  }
  if (now - last_tick_ < kTickInterval)
    return;
  last_tick_ = now;
  for (const auto& [key, seconds] : peers_.Silent(now, options_.liveness))
    Forget(key, fmt::format("silent for {:.1f} s", seconds));
  scheduler_.ExpireDeadlines(now);
  if (local_)
    local_->Supervise();
}

void Dispatcher::Shutdown(const std::string& reason) {
  v1::Envelope bye;
  bye.mutable_shutdown()->set_reason(reason);
  for (const auto& [key, peer] : peers_.peers())
    transport_->Send(key, bye);
  if (local_)
    local_->Stop();
  // Let the goodbyes of remote workers arrive, so the log says who left.
  const SteadyTime until = clock_.Now() + milliseconds(500);
  while (!peers_.empty() && clock_.Now() < until)
    Poll(milliseconds(50));
  Refresh();
}

DispatchTotals Dispatcher::totals(int run) const {
  DispatchTotals t;
  {
    std::lock_guard lock(refresh_mutex_);
    t = pool_;
  }
  const Run& r = *runs_.at(run);
  t.simulations = r.simulations;
  t.deduplicated = r.deduplicated;
  t.reused = r.reused;
  t.verifications = r.verifications;
  t.suspects = r.suspects;
  return t;
}

}  // namespace molecube
