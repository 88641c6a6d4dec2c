#include "master/dispatch/dispatcher.h"

#include <sys/eventfd.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <unordered_map>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/build_info.h"
#include "common/check.h"
#include "common/hash.h"
#include "common/proto_codec.h"
#include "common/trials.h"
#include "common/wire.h"

namespace molecube {

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

std::atomic<bool> g_stop{false};
std::atomic<int> g_wake_fd{-1};

// Large credits are served in several frames, each well under the size limit.
constexpr int kMaxTasksPerFrame = 128;
constexpr milliseconds kTickInterval{100};
constexpr milliseconds kProgressInterval{250};

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

void Dispatcher::RequestStop() {
  g_stop = true;
  const uint64_t one = 1;
  if (const int fd = g_wake_fd.load(); fd >= 0) (void)!write(fd, &one, sizeof one);
}

Dispatcher::Dispatcher(DispatchOptions options, const SimConfig& sim)
    : options_(std::move(options)),
      sim_proto_(SimConfigToProto(sim)),
      sim_hash_(SimConfigHash(sim_proto_)),
      trials_(sim.trials),
      transport_(options_.bind, options_.curve),
      scheduler_(options_.scheduler),
      wake_fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  g_wake_fd = wake_fd_;
  spdlog::info("master listening on {}{}", transport_.endpoint(),
               options_.curve ? fmt::format(" (CURVE, {} allowed worker key(s))",
                                            options_.curve->allowed_worker_keys.size())
                              : "");
}

Dispatcher::~Dispatcher() {
  g_wake_fd = -1;
  close(wake_fd_);
}

void Dispatcher::StartLocalWorkers(int count, const LocalWorkerSpec& spec) {
  if (count <= 0) return;
  std::vector<std::string> arguments{"--connect",        transport_.endpoint(),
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
  // Twins (equal genomes) are simulated once: fitness is a function of the genome.
  std::vector<int> distinct_of(genomes.size());
  std::unordered_map<uint64_t, std::vector<int>> by_hash;
  std::vector<const Genome*> distinct;
  for (size_t i = 0; i < genomes.size(); ++i) {
    std::vector<int>& same_hash = by_hash[GenomeHash(genomes[i])];
    int found = -1;
    for (int d : same_hash) {
      if (*distinct[d] == genomes[i]) found = d;
    }
    if (found < 0) {
      found = static_cast<int>(distinct.size());
      distinct.push_back(&genomes[i]);
      same_hash.push_back(found);
    } else {
      ++deduplicated_;
    }
    distinct_of[i] = found;
  }
  // One task per trial of each distinct genome; trials saved before a crash
  // need no simulation.
  const size_t trial_count = static_cast<size_t>(trials_.count);
  std::vector<std::vector<EvaluationResult>> trials(distinct.size(),
                                                    std::vector<EvaluationResult>(trial_count));
  std::vector<TrialTask> to_run;
  std::vector<std::pair<size_t, size_t>> run_slot;
  for (size_t d = 0; d < distinct.size(); ++d) {
    for (size_t k = 0; k < trial_count; ++k) {
      if (known_) {
        if (std::optional<EvaluationResult> saved = known_(*distinct[d], static_cast<int>(k))) {
          trials[d][k] = std::move(*saved);
          ++reused_;
          continue;
        }
      }
      to_run.push_back({distinct[d], static_cast<int>(k)});
      run_slot.emplace_back(d, k);
    }
  }
  const bool sink = static_cast<bool>(result_sink_);
  std::vector<EvaluationResult> fresh = RunBatch(to_run, {}, sink);
  for (size_t t = 0; t < fresh.size(); ++t) {
    trials[run_slot[t].first][run_slot[t].second] = std::move(fresh[t]);
  }
  std::vector<EvaluationResult> unique_results;
  unique_results.reserve(distinct.size());
  for (std::vector<EvaluationResult>& t : trials) unique_results.push_back(AggregateTrials(std::move(t), trials_));
  std::vector<EvaluationResult> results;
  results.reserve(genomes.size());
  for (size_t i = 0; i < genomes.size(); ++i) results.push_back(unique_results[static_cast<size_t>(distinct_of[i])]);
  return results;
}

void Dispatcher::FlushResults() {
  std::vector<TrialResult> fresh;
  for (size_t i = 0; i < batch_results_.size(); ++i) {
    if (batch_results_[i] && !batch_flushed_[i]) {
      fresh.push_back({batch_tasks_[i].genome, batch_tasks_[i].trial, *batch_results_[i]});
      batch_flushed_[i] = true;
    }
  }
  if (!fresh.empty()) result_sink_(fresh);
}

std::vector<EvaluationResult> Dispatcher::RunBatch(const std::vector<TrialTask>& tasks,
                                                   std::vector<std::vector<std::string>> excluded,
                                                   bool keep) {
  batch_tasks_ = tasks;
  batch_flushed_.assign(tasks.size(), false);
  auto last_flush = Clock::now();
  // A genome's proto is made once for all its trials.
  batch_genomes_.clear();
  batch_genome_of_.clear();
  for (size_t t = 0; t < tasks.size(); ++t) {
    if (t == 0 || tasks[t].genome != tasks[t - 1].genome) batch_genomes_.push_back(GenomeToProto(*tasks[t].genome));
    batch_genome_of_.push_back(batch_genomes_.size() - 1);
  }
  batch_results_.assign(tasks.size(), std::nullopt);
  batch_first_id_ = next_task_id_;
  next_task_id_ += tasks.size();
  scheduler_.Begin(batch_first_id_, static_cast<int>(tasks.size()), std::move(excluded));

  const auto start = Clock::now();
  auto last_progress = start;
  auto last_result = start;
  int last_done = 0;
  while (!scheduler_.Done()) {
    if (g_stop) throw Interrupted();
    if (!transport_.healthy()) {
      throw std::runtime_error("the CURVE authentication handler failed; stopping the run");
    }
    SendAssignments();
    Poll(milliseconds(20));
    Tick();
    const auto now = Clock::now();
    if (scheduler_.done_count() != last_done) {
      last_done = scheduler_.done_count();
      last_result = now;
    } else if (now - last_result > std::chrono::seconds(30)) {
      spdlog::warn("no result for 30 s: {} of {} task(s) open, {} worker(s) connected{}",
                   scheduler_.task_count() - scheduler_.done_count(), scheduler_.task_count(),
                   scheduler_.distinct_workers(),
                   options_.verify_elites ? " (verification needs a worker other than the first)" : "");
      last_result = now;
    }
    if (keep && now - last_flush >= milliseconds(250)) {
      FlushResults();
      last_flush = now;
    }
    if (progress_ && now - last_progress >= kProgressInterval) {
      last_progress = now;
      const double elapsed = Seconds(last_progress - start);
      progress_({scheduler_.done_count(), scheduler_.task_count(),
                 elapsed > 0 ? scheduler_.done_count() / elapsed : 0.0, scheduler_.worker_count()});
    }
  }
  if (keep) FlushResults();
  std::vector<EvaluationResult> results;
  results.reserve(tasks.size());
  for (size_t t = 0; t < batch_results_.size(); ++t) {
    MOLECUBE_CHECK(batch_results_[t].has_value(), "task {} of the batch has no result", t);
    results.push_back(std::move(*batch_results_[t]));
  }
  return results;
}

std::vector<EvaluationResult> Dispatcher::Verify(std::span<const Genome> genomes,
                                                 std::span<const EvaluationResult> first) {
  if (!options_.verify_elites) return {first.begin(), first.end()};
  // Every trial of every genome is verified on its own: (genome, trial) items.
  struct Item {
    size_t genome;
    int trial;
  };
  std::vector<Item> items;
  // What each item has been given so far; a result is trusted once two
  // workers agree on it.
  std::vector<std::vector<EvaluationResult>> seen;
  for (size_t i = 0; i < genomes.size(); ++i) {
    // A result of one trial may come without its trials list.
    const std::vector<EvaluationResult> own{first[i]};
    const std::vector<EvaluationResult>& trials = first[i].trials.empty() ? own : first[i].trials;
    for (size_t k = 0; k < trials.size(); ++k) {
      items.push_back({i, static_cast<int>(k)});
      EvaluationResult t = trials[k];
      t.trials.clear();
      seen.push_back({std::move(t)});
    }
  }
  std::vector<std::optional<EvaluationResult>> trusted(items.size());
  constexpr int kMaxOpinions = 5;
  for (int round = 0; round < kMaxOpinions - 1; ++round) {
    std::vector<size_t> open;
    std::vector<TrialTask> batch;
    std::vector<std::vector<std::string>> excluded;
    for (size_t i = 0; i < items.size(); ++i) {
      if (trusted[i]) continue;
      open.push_back(i);
      batch.push_back({&genomes[items[i].genome], items[i].trial});
      std::vector<std::string> workers;
      for (const EvaluationResult& r : seen[i]) workers.push_back(r.worker);
      excluded.push_back(std::move(workers));
    }
    if (open.empty()) break;
    const std::vector<EvaluationResult> again = RunBatch(batch, std::move(excluded), false);
    verifications_ += static_cast<int64_t>(again.size());
    for (size_t k = 0; k < open.size(); ++k) {
      const size_t i = open[k];
      for (const EvaluationResult& earlier : seen[i]) {
        if (earlier.SameOutcome(again[k])) trusted[i] = earlier;
      }
      seen[i].push_back(again[k]);
      if (!trusted[i]) continue;
      // Every opinion that disagrees with the agreed one is a strike.
      for (const EvaluationResult& r : seen[i]) {
        if (!r.SameOutcome(*trusted[i])) {
          Suspect(r.worker, fmt::format("fitness {} ({}) where workers {} and {} agree on {} ({}), "
                                        "genome {} trial {}",
                                        r.fitness, StatusName(r.status), trusted[i]->worker,
                                        again[k].worker, trusted[i]->fitness,
                                        StatusName(trusted[i]->status),
                                        HashToHex(GenomeHash(genomes[items[i].genome])), items[i].trial));
        }
      }
    }
  }
  std::vector<std::vector<EvaluationResult>> agreed(genomes.size());
  std::vector<std::string> disagreement(genomes.size());
  for (size_t i = 0; i < items.size(); ++i) {
    const size_t g = items[i].genome;
    if (trusted[i]) {
      agreed[g].push_back(*trusted[i]);
    } else if (disagreement[g].empty()) {
      disagreement[g] = fmt::format("workers disagree on trial {} of this genome", items[i].trial);
      spdlog::error("no two of {} workers agree on trial {} of genome {}: it is ranked as UNSTABLE",
                    seen[i].size(), items[i].trial, HashToHex(GenomeHash(genomes[g])));
    }
  }
  std::vector<EvaluationResult> out;
  for (size_t g = 0; g < genomes.size(); ++g) {
    if (disagreement[g].empty()) {
      out.push_back(AggregateTrials(std::move(agreed[g]), trials_));
      continue;
    }
    EvaluationResult r;
    r.status = EvalStatus::kUnstable;
    r.reason = disagreement[g];
    out.push_back(r);
  }
  return out;
}

void Dispatcher::Suspect(const std::string& worker_id, const std::string& detail) {
  const int strikes = ++strikes_[worker_id];
  spdlog::warn("worker {} is SUSPECT (strike {}): {}", worker_id, strikes, detail);
  suspects_.push_back({worker_id, detail});
  if (strikes < kStrikesToDrop) return;
  banned_.insert(worker_id);
  std::vector<WorkerKey> keys;
  for (const auto& [key, peer] : peers_) {
    if (peer.worker_id == worker_id) keys.push_back(key);
  }
  for (const WorkerKey& key : keys) {
    SendError(key, v1::Error::BAD_MESSAGE, "dropped: repeated results that other workers contradict");
    Forget(key, fmt::format("{} results contradicted by other workers; dropped from the run", strikes));
  }
}

std::vector<Dispatcher::SuspectEvent> Dispatcher::TakeSuspectEvents() {
  return std::exchange(suspects_, {});
}

void Dispatcher::Poll(milliseconds timeout) {
  transport_.Wait(timeout, wake_fd_);
  uint64_t drained;
  (void)!read(wake_fd_, &drained, sizeof drained);
  // Bounded, so heartbeats and deadlines are served under any load.
  for (int i = 0; i < 10000; ++i) {
    std::optional<MasterTransport::Incoming> in = transport_.Receive();
    if (!in) break;
    Handle(*in);
  }
}

void Dispatcher::SendError(const WorkerKey& peer, v1::Error::Code code, const std::string& reason) {
  v1::Envelope envelope;
  envelope.mutable_error()->set_code(code);
  envelope.mutable_error()->set_reason(reason);
  transport_.Send(peer, envelope);
}

void Dispatcher::Handle(const MasterTransport::Incoming& in) {
  const WorkerKey& peer = in.peer;
  const v1::Envelope& e = in.envelope;
  auto known = peers_.find(peer);
  if (known != peers_.end()) known->second.last_heard = Clock::now();
  switch (e.body_case()) {
    case v1::Envelope::kHello: OnHello(peer, e.hello()); return;
    case v1::Envelope::kResultBatch:
      // Results count whoever brings them: matched by task and attempt.
      OnResults(peer, e.result_batch());
      if (known == peers_.end()) SendError(peer, v1::Error::UNKNOWN_WORKER, "say hello first");
      return;
    case v1::Envelope::kWorkRequest:
      if (known == peers_.end()) {
        SendError(peer, v1::Error::UNKNOWN_WORKER, "say hello first");
      } else {
        scheduler_.Grant(peer, static_cast<int>(std::min<uint32_t>(e.work_request().credit(), 1u << 20)));
      }
      return;
    case v1::Envelope::kHeartbeat:
      if (known == peers_.end()) SendError(peer, v1::Error::UNKNOWN_WORKER, "say hello first");
      return;
    case v1::Envelope::kShutdown: OnGoodbye(peer, e.shutdown()); return;
    case v1::Envelope::kError:
      spdlog::warn("worker {} reports: {}",
                   known != peers_.end() ? known->second.worker_id : MasterTransport::PeerName(peer),
                   e.error().reason());
      if (e.error().code() == v1::Error::UNKNOWN_SIM_CONFIG && known != peers_.end()) {
        known->second.sim_config_sent = false;
      }
      return;
    default:
      spdlog::warn("dropped a message a worker does not send (body {}) from peer {}",
                   static_cast<int>(e.body_case()), MasterTransport::PeerName(peer));
      SendError(peer, v1::Error::BAD_MESSAGE, "workers do not send this message");
      return;
  }
}

void Dispatcher::OnHello(const WorkerKey& peer, const v1::Hello& hello) {
  if (hello.protocol_version() != kProtocolVersion) {
    SendError(peer, v1::Error::WRONG_VERSION,
              fmt::format("this master speaks protocol version {}, the worker's hello says {}",
                          kProtocolVersion, hello.protocol_version()));
    return;
  }
  if (hello.capacity() < 1 || hello.capacity() > 100000 || hello.threads() < 1) {
    spdlog::warn("refused a hello with capacity {} and {} threads from peer {}", hello.capacity(),
                 hello.threads(), MasterTransport::PeerName(peer));
    SendError(peer, v1::Error::BAD_MESSAGE, "capacity must be in [1, 100000], threads >= 1");
    return;
  }
  if (banned_.contains(hello.worker_id())) {
    spdlog::warn("refused worker {}: dropped earlier for contradicted results", hello.worker_id());
    SendError(peer, v1::Error::BAD_MESSAGE, "this worker was dropped from the run");
    return;
  }
  if (hello.build_id() != kBuildId) {
    spdlog::warn("worker {} runs build {}, this master {}: results must come from one build to "
                 "be reproducible",
                 hello.worker_id(), hello.build_id(), kBuildId);
  }
  const bool again = peers_.contains(peer);
  peers_[peer] = Peer{hello.worker_id(), Clock::now(), false};
  scheduler_.AddWorker(peer, static_cast<int>(hello.capacity()), hello.worker_id());
  spdlog::info("worker {} {}: {} thread(s), capacity {}", hello.worker_id(),
               again ? "said hello again" : "joined", hello.threads(), hello.capacity());
}

void Dispatcher::OnResults(const WorkerKey& peer, const v1::ResultBatch& batch) {
  const auto now = Clock::now();
  for (const v1::TaskResult& r : batch.results()) {
    switch (scheduler_.OnResult(peer, r.task_id(), r.attempt(), now)) {
      case Scheduler::ResultFate::kAccepted: {
        EvaluationResult result = ResultFromProto(r.result());
        // Who produced it, as far as the master knows: the connection's worker.
        if (auto known = peers_.find(peer); known != peers_.end()) result.worker = known->second.worker_id;
        if (result.status == EvalStatus::kOk && !std::isfinite(result.fitness)) {
          result.status = EvalStatus::kUnstable;
          result.reason = "the worker returned a non-finite fitness";
        }
        if (result.status != EvalStatus::kOk && result.status != EvalStatus::kUnstable &&
            result.status != EvalStatus::kInvalid) {
          result.status = EvalStatus::kInvalid;
          result.reason = "the worker returned no status";
        }
        batch_results_[r.task_id() - batch_first_id_] = std::move(result);
        ++simulations_;
        break;
      }
      case Scheduler::ResultFate::kDuplicate:
        spdlog::debug("dropped a late or duplicate result for task {} attempt {}", r.task_id(),
                      r.attempt());
        break;
      case Scheduler::ResultFate::kUnknown:
        spdlog::warn("dropped a result for task {} attempt {} from peer {}: no such task in this "
                     "generation",
                     r.task_id(), r.attempt(), MasterTransport::PeerName(peer));
        break;
    }
  }
}

void Dispatcher::OnGoodbye(const WorkerKey& peer, const v1::Shutdown& bye) {
  auto known = peers_.find(peer);
  if (known == peers_.end()) return;
  spdlog::info("worker {} leaves ({}), handing back {} task(s)", known->second.worker_id,
               bye.reason(), bye.returned_task_ids_size());
  scheduler_.RemoveWorker(peer, /*lost=*/false);
  peers_.erase(known);
}

void Dispatcher::Forget(const WorkerKey& peer, const std::string& why) {
  auto known = peers_.find(peer);
  if (known == peers_.end()) return;
  const int held = scheduler_.Held(peer);
  spdlog::warn("worker {} lost: {}; {} task(s) it held go back to the queue",
               known->second.worker_id, why, held);
  scheduler_.RemoveWorker(peer);
  peers_.erase(known);
}

void Dispatcher::SendAssignments() {
  for (Scheduler::Assignment& a : scheduler_.Assign(Clock::now())) {
    Peer& peer = peers_.at(a.worker);
    for (size_t begin = 0; begin < a.tasks.size(); begin += kMaxTasksPerFrame) {
      v1::Envelope envelope;
      v1::TaskBatch* batch = envelope.mutable_task_batch();
      batch->set_run_id(options_.run_id);
      batch->set_generation(static_cast<uint32_t>(generation_));
      batch->set_sim_config_hash(sim_hash_);
      if (!peer.sim_config_sent) *batch->mutable_sim_config() = sim_proto_;
      const size_t end = std::min(a.tasks.size(), begin + kMaxTasksPerFrame);
      for (size_t i = begin; i < end; ++i) {
        v1::Task* task = batch->add_tasks();
        task->set_task_id(a.tasks[i].first);
        task->set_attempt(a.tasks[i].second);
        const size_t t = a.tasks[i].first - batch_first_id_;
        *task->mutable_genome() = batch_genomes_[batch_genome_of_[t]];
        task->set_trial(static_cast<uint32_t>(batch_tasks_[t].trial));
      }
      if (!transport_.Send(a.worker, envelope)) {
        Forget(a.worker, "unreachable");
        break;
      }
      peer.sim_config_sent = true;
    }
  }
}

void Dispatcher::Tick() {
  const auto now = Clock::now();
  if (now - last_heartbeat_ >= options_.heartbeat) {
    last_heartbeat_ = now;
    v1::Envelope heartbeat;
    heartbeat.mutable_heartbeat();
    std::vector<WorkerKey> unreachable;
    for (const auto& [key, peer] : peers_) {
      if (!transport_.Send(key, heartbeat)) unreachable.push_back(key);
    }
    for (const WorkerKey& key : unreachable) Forget(key, "unreachable");
  }
  if (now - last_tick_ < kTickInterval) return;
  last_tick_ = now;
  std::vector<std::pair<WorkerKey, double>> silent;
  for (const auto& [key, peer] : peers_) {
    if (now - peer.last_heard > options_.liveness) silent.emplace_back(key, Seconds(now - peer.last_heard));
  }
  for (const auto& [key, seconds] : silent) Forget(key, fmt::format("silent for {:.1f} s", seconds));
  scheduler_.ExpireDeadlines(now);
  if (local_) local_->Supervise();
}

void Dispatcher::Shutdown(const std::string& reason) {
  v1::Envelope bye;
  bye.mutable_shutdown()->set_reason(reason);
  for (const auto& [key, peer] : peers_) transport_.Send(key, bye);
  if (local_) local_->Stop();
  // Let the goodbyes of remote workers arrive, so the log says who left.
  const auto until = Clock::now() + milliseconds(500);
  while (!peers_.empty() && Clock::now() < until) Poll(milliseconds(50));
}

DispatchTotals Dispatcher::totals() const {
  DispatchTotals t;
  t.simulations = simulations_;
  t.deduplicated = deduplicated_;
  t.scheduler = scheduler_.counters();
  t.transport = transport_.counters();
  t.local_restarts = local_ ? local_->restarts() : 0;
  t.verifications = verifications_;
  t.reused = reused_;
  t.suspects = static_cast<int64_t>(strikes_.size());
  return t;
}

}  // namespace molecube
