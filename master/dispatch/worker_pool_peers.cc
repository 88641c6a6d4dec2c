// The pool's side of the workers: a hello, the calibration of the
// worker's physics for every run (physics_check.h), its admission to the
// scheduler, and its going: a goodbye, a loss, or a ban after strikes.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/build_info.h"
#include "common/proto_codec.h"
#include "master/dispatch/worker_pool.h"

namespace molecube {

void WorkerPool::Suspect(const std::string& worker_id, const std::string& detail) {
  const int strikes = peers_.Strike(worker_id);
  tally_.Strike(worker_id);
  spdlog::warn("worker {} is SUSPECT (strike {}): {}", worker_id, strikes, detail);
  if (!peers_.banned(worker_id))
    return;
  for (const WorkerKey& key : peers_.KeysOf(worker_id)) {
    SendError(key, v1::Error::BAD_MESSAGE,
              "dropped: repeated results that other workers contradict");
    Forget(key,
           fmt::format("{} results contradicted by other workers; dropped from the run", strikes));
  }
}

void WorkerPool::OnHello(const WorkerKey& peer, const v1::Hello& hello) {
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
      hello.capacity(), calibration_items_);
  tally_.Hello(hello.worker_id(), static_cast<int>(hello.threads()));
  StartCalibration(peer, *peers_.Find(peer));
}

void WorkerPool::StartCalibration(const WorkerKey& key, PeerRegistry::Peer& peer) {
  peer.calibration.assign(calibration_items_, std::nullopt);
  // One batch per run, under its own sim config; ids in turn.
  size_t offset = 0;
  for (const std::unique_ptr<Run>& run : runs_) {
    run->calibration_offset = offset;
    v1::Envelope envelope;
    v1::TaskBatch* batch = envelope.mutable_task_batch();
    batch->set_run_id(run->run_id);
    batch->set_generation(static_cast<uint32_t>(run->generation.load()));
    batch->set_sim_config_hash(run->sim_hash);
    *batch->mutable_sim_config() = run->sim_proto;
    run->physics.AddTasks(batch, PhysicsCheck::kFirstTaskId + offset);
    offset += run->physics.size();
    if (!transport_->Send(key, envelope)) {
      Forget(key, "unreachable");
      return;
    }
    peer.sim_configs_sent.insert(run->sim_hash);
  }
}

void WorkerPool::OnCalibrationResult(const WorkerKey& key, const v1::TaskResult& r) {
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

void WorkerPool::FinishCalibration(const WorkerKey& key, PeerRegistry::Peer& peer) {
  std::vector<std::vector<EvaluationResult>> got(runs_.size());  // per run
  for (size_t r = 0; r < runs_.size(); ++r) {
    for (size_t i = 0; i < runs_[r]->physics.size(); ++i)
      got[r].push_back(std::move(*peer.calibration[runs_[r]->calibration_offset + i]));
  }
  peer.calibration.clear();
  // Against the references there are, before any run takes this worker's
  // bits as its reference: a refused worker sets none.
  std::string difference, reference_worker;
  std::vector<bool> other(runs_.size(), false);
  for (size_t r = 0; r < runs_.size(); ++r) {
    const std::optional<PhysicsReference>& reference = runs_[r]->physics.reference();
    if (!reference)
      continue;
    std::string d = PhysicsDifference(*reference, got[r]);
    if (d.empty())
      continue;
    other[r] = true;
    if (difference.empty()) {
      difference = runs_.size() == 1 ? d : fmt::format("run {}: {}", runs_[r]->run_id, d);
      reference_worker = reference->results.front().worker;
    }
  }
  if (!difference.empty() && !options_.accept_any_physics) {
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
    return;
  }
  for (size_t r = 0; r < runs_.size(); ++r) {
    Run& run = *runs_[r];
    const PhysicsCheck::Judgement judgement = run.physics.Judge(got[r]);
    if (judgement.verdict == PhysicsCheck::Verdict::kReference) {
      spdlog::info(
          "worker {} sets the {}physics reference ({} calibration simulations)", peer.worker_id,
          runs_.size() == 1 ? "run's " : fmt::format("run {}'s ", run.run_id), got[r].size());
      if (run.reference_sink)
        run.reference_sink(*run.physics.reference());
    } else if (judgement.verdict == PhysicsCheck::Verdict::kOther && run.other_physics_sink) {
      run.other_physics_sink(peer.worker_id, judgement.difference);
    }
  }
  if (!difference.empty()) {
    spdlog::warn(
        "worker {} simulates OTHER PHYSICS than the run's reference (worker {}), admitted "
        "(--accept-any-physics): this run is not reproducible\n{}",
        peer.worker_id, reference_worker, difference);
    ++other_physics_admitted_;
  } else {
    spdlog::debug("worker {}: its calibration simulations equal the references bit for bit",
                  peer.worker_id);
  }
  Admit(key, peer);
}

void WorkerPool::Admit(const WorkerKey& key, PeerRegistry::Peer& peer) {
  peer.admitted = true;
  scheduler_.AddWorker(key, peer.capacity, peer.worker_id);
  scheduler_.Grant(key, peer.pending_credit);
  peer.pending_credit = 0;
  spdlog::info("worker {} joined (capacity {})", peer.worker_id, peer.capacity);
  tally_.Admitted(peer.worker_id);
}

void WorkerPool::OnGoodbye(const WorkerKey& peer, const v1::Shutdown& bye) {
  const PeerRegistry::Peer* known = peers_.Find(peer);
  if (!known)
    return;
  spdlog::info("worker {} leaves ({}), handing back {} task(s)", known->worker_id, bye.reason(),
               bye.returned_task_ids_size());
  tally_.Left(known->worker_id);
  scheduler_.RemoveWorker(peer, /*lost=*/false);
  peers_.Remove(peer);
}

void WorkerPool::Forget(const WorkerKey& peer, const std::string& why) {
  const PeerRegistry::Peer* known = peers_.Find(peer);
  if (!known)
    return;
  spdlog::warn("worker {} lost: {}; {} task(s) it held go back to the queue", known->worker_id, why,
               scheduler_.Held(peer));
  tally_.Lost(known->worker_id);
  scheduler_.RemoveWorker(peer);
  peers_.Remove(peer);
}

}  // namespace molecube
