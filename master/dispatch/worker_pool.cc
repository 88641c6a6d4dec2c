#include "master/dispatch/worker_pool.h"

#include <cmath>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/check.h"
#include "common/hash.h"
#include "common/proto_codec.h"
#include "common/wire.h"

namespace molecube {

namespace {

using std::chrono::milliseconds;

// Large credits are served in several frames, each well under the size limit.
constexpr int kMaxTasksPerFrame = 128;
constexpr milliseconds kTickInterval{100};
constexpr milliseconds kProgressInterval{250};

double Seconds(SteadyTime::duration d) {
  return std::chrono::duration<double>(d).count();
}

// The pool will not serve the batch: its waiter throws Interrupted.
void Release(Batch& batch) {
  {
    MutexLock lock(batch.mutex);
    batch.abandoned = true;
  }
  batch.changed.NotifyAll();
}

}  // namespace

WorkerPool::Run::Run(std::string id, const SimConfig& sim)
    : run_id(std::move(id)),
      sim_proto(SimConfigToProto(sim)),
      sim_hash(SimConfigHash(sim_proto)),
      physics(sim) {}

WorkerPool::WorkerPool(DispatchOptions options, const SimConfig& sim,
                       std::unique_ptr<Transport> transport, const Clock& clock)
    : options_(std::move(options)),
      transport_(std::move(transport)),
      clock_(clock),
      scheduler_(options_.scheduler),
      own_stop_(options_.stop == nullptr ? std::make_unique<StopToken>() : nullptr),
      stop_(options_.stop != nullptr ? *options_.stop : *own_stop_) {
  AddRun(options_.run_id, sim);
  Refresh();
}

WorkerPool::~WorkerPool() = default;

int WorkerPool::AddRun(const std::string& run_id, const SimConfig& sim) {
  MOLECUBE_CHECK(peers_.empty(), "a run joins the pool before its workers do");
  const int index = static_cast<int>(runs_.size());
  runs_.push_back(std::make_unique<Run>(run_id, sim));
  calibration_items_ += runs_.back()->physics.size();
  return index;
}

void WorkerPool::set_physics_reference(PhysicsReference reference, int run) {
  Run& r = *runs_.at(run);
  calibration_items_ -= r.physics.size();
  r.physics.set_reference(std::move(reference));
  calibration_items_ += r.physics.size();
}

void WorkerPool::Wake() {
  WakeFd(stop_.wake_fd());
}

void WorkerPool::StartLocalWorkers(int count, const LocalWorkerSpec& spec) {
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

void WorkerPool::Submit(std::shared_ptr<Batch> batch) {
  {
    MutexLock lock(inbox_mutex_);
    if (abandoned_)
      throw Interrupted();
    inbox_.push_back(std::move(batch));
    ++submitted_;
  }
  Wake();
}

void WorkerPool::PostStrikes(std::vector<SuspectEvent> strikes) {
  if (strikes.empty())
    return;
  {
    MutexLock lock(inbox_mutex_);
    for (SuspectEvent& s : strikes)
      strike_inbox_.push_back(std::move(s));
  }
  Wake();
}

void WorkerPool::TakeSubmissions() {
  // Strikes first: a run posts them before it submits the next round.
  TakeStrikes();
  std::vector<std::shared_ptr<Batch>> taken;
  {
    MutexLock lock(inbox_mutex_);
    taken.swap(inbox_);
  }
  const SteadyTime now = clock_.Now();
  for (std::shared_ptr<Batch>& batch : taken) {
    const int count = static_cast<int>(batch->tasks.size());
    batch->generation = runs_[static_cast<size_t>(batch->run)]->generation;
    batch->first_id = next_task_id_;
    batch->start = now;
    next_task_id_ += static_cast<uint64_t>(count);
    scheduler_.Add(batch->first_id, count, std::move(batch->excluded));
    if (count == 0) {  // nothing to simulate: complete already
      batch->changed.NotifyAll();
      continue;
    }
    open_[batch->first_id] = std::move(batch);
  }
}

void WorkerPool::TakeStrikes() {
  std::vector<SuspectEvent> strikes;
  {
    MutexLock lock(inbox_mutex_);
    strikes.swap(strike_inbox_);
  }
  for (const SuspectEvent& strike : strikes)
    Suspect(strike.worker_id, strike.detail);
}

Batch* WorkerPool::BatchOf(uint64_t task_id) {
  auto it = open_.upper_bound(task_id);
  if (it == open_.begin())
    return nullptr;
  --it;
  Batch* batch = it->second.get();
  return task_id - batch->first_id < batch->tasks.size() ? batch : nullptr;
}

void WorkerPool::Abandon() {
  std::vector<std::shared_ptr<Batch>> waiting;
  {
    MutexLock lock(inbox_mutex_);
    abandoned_ = true;
    waiting.swap(inbox_);
  }
  for (const std::shared_ptr<Batch>& batch : waiting)
    Release(*batch);
  // The open batches stay open: results still in flight (Shutdown polls for
  // the goodbyes) land in them, with no one waiting.
  for (const auto& [id, batch] : open_)
    Release(*batch);
}

void WorkerPool::Serve(const std::function<bool()>& until) {
  last_result_ = last_progress_ = clock_.Now();
  try {
    while (!until())
      Step();
    // A run's last strikes come after its last batch: logged and banned too.
    TakeStrikes();
    Refresh();
    RefreshRows();
  } catch (...) {
    Abandon();
    Refresh();
    RefreshRows();
    throw;
  }
}

void ServeWhile(WorkerPool& pool, const std::function<void()>& run) {
  std::exception_ptr failure;
  std::atomic<bool> finished{false};
  std::thread thread([&] {
    try {
      run();
    } catch (...) {
      failure = std::current_exception();
    }
    finished = true;
    pool.Wake();
  });
  try {
    pool.Serve([&] {
      return finished.load();
    });
  } catch (...) {
    thread.join();
    throw;
  }
  thread.join();
  if (failure)
    std::rethrow_exception(failure);
}

void WorkerPool::Step() {
  if (stop_.requested())
    throw Interrupted();
  if (!transport_->healthy())
    throw std::runtime_error("the CURVE authentication handler failed; stopping the run");
  TakeSubmissions();
  SendAssignments();
  Poll(milliseconds(20));
  Tick();
  WatchForNoResults();
  ReportProgress();
  Refresh();
  // The worker table is a copy of a row per worker: four times a second.
  if (const SteadyTime now = clock_.Now(); now - last_rows_ >= kProgressInterval) {
    last_rows_ = now;
    RefreshRows();
  }
}

void WorkerPool::WatchForNoResults() {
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
}

void WorkerPool::Refresh() {
  DispatchTotals t;
  t.scheduler = scheduler_.counters();
  t.transport = transport_->counters();
  t.local_restarts = local_ ? local_->restarts() : 0;
  t.calibrations = calibrations_;
  t.other_physics_refused = other_physics_refused_;
  t.other_physics_admitted = other_physics_admitted_;
  connected_ = scheduler_.worker_count();
  MutexLock lock(figures_mutex_);
  figures_ = t;
}

void WorkerPool::RefreshRows() {
  std::vector<WorkerRow> rows = tally_.Rows();
  MutexLock lock(figures_mutex_);
  rows_ = std::move(rows);
}

DispatchTotals WorkerPool::totals(int run) const {
  DispatchTotals t;
  {
    MutexLock lock(figures_mutex_);
    t = figures_;
  }
  t.simulations = runs_.at(run)->simulations;
  return t;
}

std::vector<WorkerRow> WorkerPool::worker_rows() const {
  MutexLock lock(figures_mutex_);
  return rows_;
}

void WorkerPool::ReportProgress() {
  const SteadyTime now = clock_.Now();
  if (now - last_progress_ < kProgressInterval)
    return;
  if (!progress_ || open_.empty())
    return;
  last_progress_ = now;
  // Over the open batches (one, but in a campaign).
  int done = 0, total = 0;
  SteadyTime start = now;
  for (const auto& [id, batch] : open_) {
    {
      MutexLock lock(batch->mutex);
      done += batch->done;
    }
    total += static_cast<int>(batch->tasks.size());
    start = std::min(start, batch->start);
  }
  const double elapsed = Seconds(now - start);
  progress_({done, total, elapsed > 0 ? done / elapsed : 0.0, scheduler_.worker_count()});
}

void WorkerPool::Poll(milliseconds timeout) {
  transport_->Wait(timeout, stop_.wake_fd());
  stop_.Drain();
  // Bounded, so heartbeats and deadlines are served under any load.
  for (int i = 0; i < 10000; ++i) {
    std::optional<Transport::Incoming> in = transport_->Receive();
    if (!in)
      break;
    Handle(*in);
  }
}

void WorkerPool::SendError(const WorkerKey& peer, v1::Error::Code code, const std::string& reason) {
  v1::Envelope envelope;
  envelope.mutable_error()->set_code(code);
  envelope.mutable_error()->set_reason(reason);
  transport_->Send(peer, envelope);
}

void WorkerPool::Handle(const Transport::Incoming& in) {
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

void WorkerPool::OnResults(const WorkerKey& peer, const v1::ResultBatch& batch) {
  const SteadyTime now = clock_.Now();
  for (const v1::TaskResult& r : batch.results()) {
    if (PhysicsCheck::IsCalibrationTask(r.task_id())) {
      OnCalibrationResult(peer, r);
      continue;
    }
    switch (scheduler_.OnResult(peer, r.task_id(), r.attempt(), now)) {
      case Scheduler::ResultFate::kAccepted:
        Accept(peer, r);
        break;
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

// A result the scheduler accepted, cleaned and put into its batch.
void WorkerPool::Accept(const WorkerKey& peer, const v1::TaskResult& r) {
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
  bool complete = false;
  {
    MutexLock lock(owner->mutex);
    owner->results[t] = std::move(result);
    owner->fresh.push_back(t);
    ++owner->done;
    complete = owner->complete();
  }
  if (complete) {
    owner->changed.NotifyAll();
    open_.erase(owner->first_id);  // the waiter holds it still
  }
}

void WorkerPool::SendAssignments() {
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

void WorkerPool::Tick() {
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

void WorkerPool::Shutdown(const std::string& reason) {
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
  RefreshRows();
}

}  // namespace molecube
