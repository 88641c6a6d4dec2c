#include "master/dispatch/dispatcher.h"

#include <atomic>
#include <cmath>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include "common/build_info.h"
#include "common/check.h"
#include "common/hash.h"
#include "common/proto_codec.h"
#include "common/wire.h"
#include "master/dispatch/verification.h"

namespace molecube {

namespace {

using std::chrono::milliseconds;

std::atomic<bool> g_stop{false};
std::atomic<int> g_wake_fd{-1};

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

void Dispatcher::RequestStop() {
  g_stop = true;
  const uint64_t one = 1;
  if (const int fd = g_wake_fd.load(); fd >= 0)
    (void)!write(fd, &one, sizeof one);
}

Dispatcher::Dispatcher(DispatchOptions options, const SimConfig& sim,
                       std::unique_ptr<Transport> transport, const Clock& clock)
    : options_(std::move(options)),
      sim_proto_(SimConfigToProto(sim)),
      sim_hash_(SimConfigHash(sim_proto_)),
      trials_(sim.trials),
      transport_(std::move(transport)),
      clock_(clock),
      scheduler_(options_.scheduler),
      wake_fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)),
      physics_(sim) {
  g_wake_fd = wake_fd_;
}

void Dispatcher::set_physics_reference(PhysicsReference reference) {
  physics_.set_reference(std::move(reference));
}

Dispatcher::~Dispatcher() {
  g_wake_fd = -1;
  close(wake_fd_);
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
  BatchPlan plan(genomes, trials_, saved_);
  deduplicated_ += plan.twins();
  reused_ += plan.reused();
  std::vector<EvaluationResult> fresh = RunBatch(plan.tasks(), {}, static_cast<bool>(result_sink_));
  return std::move(plan).Results(std::move(fresh));
}

void Dispatcher::FlushResults() {
  std::vector<TrialResult> fresh;
  for (size_t i = 0; i < batch_.results.size(); ++i) {
    if (batch_.results[i] && !batch_.flushed[i]) {
      fresh.push_back({batch_.tasks[i].genome, batch_.tasks[i].trial, *batch_.results[i]});
      batch_.flushed[i] = true;
    }
  }
  if (!fresh.empty())
    result_sink_(fresh);
}

std::vector<EvaluationResult> Dispatcher::RunBatch(const std::vector<TrialTask>& tasks,
                                                   std::vector<std::vector<std::string>> excluded,
                                                   bool keep) {
  batch_.tasks = tasks;
  batch_.flushed.assign(tasks.size(), false);
  batch_.genomes.clear();
  batch_.genome_of.clear();
  for (size_t t = 0; t < tasks.size(); ++t) {
    if (t == 0 || tasks[t].genome != tasks[t - 1].genome)
      batch_.genomes.push_back(GenomeToProto(*tasks[t].genome));
    batch_.genome_of.push_back(batch_.genomes.size() - 1);
  }
  batch_.results.assign(tasks.size(), std::nullopt);
  batch_.first_id = next_task_id_;
  next_task_id_ += tasks.size();
  scheduler_.Begin(batch_.first_id, static_cast<int>(tasks.size()), std::move(excluded));

  const SteadyTime start = clock_.Now();
  SteadyTime last_flush = start;
  SteadyTime last_result = start;
  last_progress_ = start;
  int last_done = 0;
  while (!scheduler_.Done()) {
    if (g_stop)
      throw Interrupted();
    if (!transport_->healthy()) {
      throw std::runtime_error("the CURVE authentication handler failed; stopping the run");
    }
    SendAssignments();
    Poll(milliseconds(20));
    Tick();
    const SteadyTime now = clock_.Now();
    if (scheduler_.done_count() != last_done) {
      last_done = scheduler_.done_count();
      last_result = now;
    } else if (now - last_result > std::chrono::seconds(30)) {
      spdlog::warn(
          "no result for 30 s: {} of {} task(s) open, {} worker(s) connected{}",
          scheduler_.task_count() - scheduler_.done_count(), scheduler_.task_count(),
          scheduler_.distinct_workers(),
          options_.verify_elites ? " (verification needs a worker other than the first)" : "");
      last_result = now;
    }
    if (keep && now - last_flush >= kFlushInterval) {
      FlushResults();
      last_flush = now;
    }
    ReportProgress(start);
  }
  if (keep)
    FlushResults();
  std::vector<EvaluationResult> results;
  results.reserve(tasks.size());
  for (size_t t = 0; t < batch_.results.size(); ++t) {
    MOLECUBE_CHECK(batch_.results[t].has_value(), "task {} of the batch has no result", t);
    results.push_back(std::move(*batch_.results[t]));
  }
  return results;
}

void Dispatcher::ReportProgress(SteadyTime start) {
  const SteadyTime now = clock_.Now();
  if (!progress_ || now - last_progress_ < kProgressInterval)
    return;
  last_progress_ = now;
  const double elapsed = Seconds(now - start);
  progress_({scheduler_.done_count(), scheduler_.task_count(),
             elapsed > 0 ? scheduler_.done_count() / elapsed : 0.0, scheduler_.worker_count()});
}

std::vector<EvaluationResult> Dispatcher::Verify(std::span<const Genome> genomes,
                                                 std::span<const EvaluationResult> first) {
  if (!options_.verify_elites)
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
    for (const Verification::Strike& strike : verification.Record(again)) {
      Suspect(strike.worker_id, strike.detail);
    }
  }
  return verification.Results(trials_);
}

void Dispatcher::Suspect(const std::string& worker_id, const std::string& detail) {
  const int strikes = peers_.Strike(worker_id);
  tally_.Strike(worker_id);
  spdlog::warn("worker {} is SUSPECT (strike {}): {}", worker_id, strikes, detail);
  suspects_.push_back({worker_id, detail});
  if (!peers_.banned(worker_id))
    return;
  for (const WorkerKey& key : peers_.KeysOf(worker_id)) {
    SendError(key, v1::Error::BAD_MESSAGE,
              "dropped: repeated results that other workers contradict");
    Forget(key,
           fmt::format("{} results contradicted by other workers; dropped from the run", strikes));
  }
}

std::vector<Dispatcher::SuspectEvent> Dispatcher::TakeSuspectEvents() {
  return std::exchange(suspects_, {});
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
        known->sim_config_sent = false;
      }
      return;
    default:
      spdlog::warn("dropped a message a worker does not send (body {}) from peer {}",
                   static_cast<int>(e.body_case()), PeerName(peer));
      SendError(peer, v1::Error::BAD_MESSAGE, "workers do not send this message");
      return;
  }
}

void Dispatcher::OnHello(const WorkerKey& peer, const v1::Hello& hello) {
  if (std::optional<PeerRegistry::Refusal> refusal = peers_.CheckHello(hello)) {
    spdlog::warn("refused the hello of worker {} (peer {}): {}", hello.worker_id(), PeerName(peer),
                 refusal->reason);
    SendError(peer, refusal->code, refusal->reason);
    return;
  }
  if (hello.build_id() != kBuildId) {
    spdlog::warn(
        "worker {} runs build {}, this master {}: results must come from one build to "
        "be reproducible",
        hello.worker_id(), hello.build_id(), kBuildId);
  }
  if (const PeerRegistry::Peer* known = peers_.Find(peer);
      known && known->worker_id == hello.worker_id()) {
    // A hello again on a connection the master knows (the worker missed an
    // answer): nothing to start over, its calibration or its tasks go on.
    spdlog::debug("worker {} said hello again", hello.worker_id());
    return;
  }
  scheduler_.RemoveWorker(peer, /*lost=*/false);
  const bool fresh =
      peers_.Join(peer, hello.worker_id(), static_cast<int>(hello.capacity()), clock_.Now());
  spdlog::info(
      "worker {} {}: {} thread(s), capacity {}; checking its physics ({} calibration "
      "simulations)",
      hello.worker_id(), fresh ? "says hello" : "says hello under a new id", hello.threads(),
      hello.capacity(), physics_.size());
  tally_.Hello(hello.worker_id(), static_cast<int>(hello.threads()));
  StartCalibration(peer, *peers_.Find(peer));
}

void Dispatcher::StartCalibration(const WorkerKey& key, PeerRegistry::Peer& peer) {
  peer.calibration.assign(physics_.size(), std::nullopt);
  v1::Envelope envelope;
  v1::TaskBatch* batch = envelope.mutable_task_batch();
  batch->set_run_id(options_.run_id);
  batch->set_generation(static_cast<uint32_t>(generation_));
  batch->set_sim_config_hash(sim_hash_);
  *batch->mutable_sim_config() = sim_proto_;
  physics_.AddTasks(batch);
  if (!transport_->Send(key, envelope)) {
    Forget(key, "unreachable");
    return;
  }
  peer.sim_config_sent = true;
}

void Dispatcher::OnCalibrationResult(const WorkerKey& key, const v1::TaskResult& r) {
  PeerRegistry::Peer* peer = peers_.Find(key);
  const uint64_t index = r.task_id() - PhysicsCheck::kFirstTaskId;
  if (!peer || peer->admitted || index >= peer->calibration.size() || peer->calibration[index]) {
    return;
  }
  EvaluationResult result = ResultFromProto(r.result());
  result.worker = peer->worker_id;
  peer->calibration[index] = std::move(result);
  ++calibrations_;
  for (const std::optional<EvaluationResult>& c : peer->calibration) {
    if (!c)
      return;
  }
  FinishCalibration(key, *peer);
}

void Dispatcher::FinishCalibration(const WorkerKey& key, PeerRegistry::Peer& peer) {
  std::vector<EvaluationResult> got;
  for (std::optional<EvaluationResult>& c : peer.calibration)
    got.push_back(std::move(*c));
  peer.calibration.clear();
  const PhysicsCheck::Judgement judgement = physics_.Judge(got);
  switch (judgement.verdict) {
    case PhysicsCheck::Verdict::kReference:
      spdlog::info("worker {} sets the run's physics reference ({} calibration simulations)",
                   peer.worker_id, got.size());
      if (reference_sink_)
        reference_sink_(*physics_.reference());
      Admit(key, peer);
      return;
    case PhysicsCheck::Verdict::kSame:
      spdlog::debug("worker {}: its {} calibration simulations equal the reference bit for bit",
                    peer.worker_id, got.size());
      Admit(key, peer);
      return;
    case PhysicsCheck::Verdict::kOther:
      break;
  }
  const std::string& reference_worker = physics_.reference()->results.front().worker;
  const std::string& difference = judgement.difference;
  if (options_.accept_any_physics) {
    spdlog::warn(
        "worker {} simulates OTHER PHYSICS than the run's reference (worker {}), admitted "
        "(--accept-any-physics): this run is not reproducible\n{}",
        peer.worker_id, reference_worker, difference);
    ++other_physics_admitted_;
    if (other_physics_sink_)
      other_physics_sink_(peer.worker_id, difference);
    Admit(key, peer);
    return;
  }
  spdlog::error(
      "refused worker {}: its simulator gives other bits than the run's physics reference "
      "(worker {}); --accept-any-physics would admit it, and the run would not be "
      "reproducible\n{}",
      peer.worker_id, reference_worker, difference);
  ++other_physics_refused_;
  tally_.Refused(peer.worker_id);
  SendError(key, v1::Error::OTHER_PHYSICS,
            fmt::format("this worker's simulator gives other bits than the run's (worker {}): {}",
                        reference_worker, difference.substr(0, difference.find('\n'))));
  peers_.Remove(key);
}

void Dispatcher::Admit(const WorkerKey& key, PeerRegistry::Peer& peer) {
  peer.admitted = true;
  scheduler_.AddWorker(key, peer.capacity, peer.worker_id);
  scheduler_.Grant(key, peer.pending_credit);
  peer.pending_credit = 0;
  spdlog::info("worker {} joined (capacity {})", peer.worker_id, peer.capacity);
  tally_.Admitted(peer.worker_id);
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
        batch_.results[r.task_id() - batch_.first_id] = std::move(result);
        ++simulations_;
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

void Dispatcher::OnGoodbye(const WorkerKey& peer, const v1::Shutdown& bye) {
  const PeerRegistry::Peer* known = peers_.Find(peer);
  if (!known)
    return;
  spdlog::info("worker {} leaves ({}), handing back {} task(s)", known->worker_id, bye.reason(),
               bye.returned_task_ids_size());
  tally_.Left(known->worker_id);
  scheduler_.RemoveWorker(peer, /*lost=*/false);
  peers_.Remove(peer);
}

void Dispatcher::Forget(const WorkerKey& peer, const std::string& why) {
  const PeerRegistry::Peer* known = peers_.Find(peer);
  if (!known)
    return;
  spdlog::warn("worker {} lost: {}; {} task(s) it held go back to the queue", known->worker_id, why,
               scheduler_.Held(peer));
  tally_.Lost(known->worker_id);
  scheduler_.RemoveWorker(peer);
  peers_.Remove(peer);
}

void Dispatcher::SendAssignments() {
  for (Scheduler::Assignment& a : scheduler_.Assign(clock_.Now())) {
    PeerRegistry::Peer& peer = *peers_.Find(a.worker);
    for (size_t begin = 0; begin < a.tasks.size(); begin += kMaxTasksPerFrame) {
      v1::Envelope envelope;
      v1::TaskBatch* batch = envelope.mutable_task_batch();
      batch->set_run_id(options_.run_id);
      batch->set_generation(static_cast<uint32_t>(generation_));
      batch->set_sim_config_hash(sim_hash_);
      if (!peer.sim_config_sent)
        *batch->mutable_sim_config() = sim_proto_;
      const size_t end = std::min(a.tasks.size(), begin + kMaxTasksPerFrame);
      for (size_t i = begin; i < end; ++i) {
        v1::Task* task = batch->add_tasks();
        task->set_task_id(a.tasks[i].first);
        task->set_attempt(a.tasks[i].second);
        const size_t t = a.tasks[i].first - batch_.first_id;
        *task->mutable_genome() = batch_.genomes[batch_.genome_of[t]];
        task->set_trial(static_cast<uint32_t>(batch_.tasks[t].trial));
      }
      if (!transport_->Send(a.worker, envelope)) {
        Forget(a.worker, "unreachable");
        break;
      }
      peer.sim_config_sent = true;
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
}

DispatchTotals Dispatcher::totals() const {
  DispatchTotals t;
  t.simulations = simulations_;
  t.deduplicated = deduplicated_;
  t.scheduler = scheduler_.counters();
  t.transport = transport_->counters();
  t.local_restarts = local_ ? local_->restarts() : 0;
  t.verifications = verifications_;
  t.reused = reused_;
  t.suspects = peers_.suspects();
  t.calibrations = calibrations_;
  t.other_physics_refused = other_physics_refused_;
  t.other_physics_admitted = other_physics_admitted_;
  return t;
}

}  // namespace molecube
