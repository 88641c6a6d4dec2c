// In-process fakes behind the worker pool's seams, for unit tests of its
// logic without sockets or sleeps: a clock that moves only when told to (or
// when the pool waits with nothing to read), and a transport whose
// peers are scripted workers that answer at once. The real processes over
// real sockets are the integration tests' (tests/integration/).
#pragma once

#include <deque>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "common/clock.h"
#include "common/evaluation.h"
#include "common/genome.h"
#include "common/proto_codec.h"
#include "common/wire.h"
#include "master/dispatch/physics_check.h"
#include "master/dispatch/transport.h"
#include "tests/common/fake_clock.h"

namespace molecube::testing {

// What a fake worker returns for a trial of a genome: a figure of the
// genome's hash, so that twins agree and distinct genomes do not.
inline double FakeFitness(const v1::Genome& genome, int trial) {
  return static_cast<double>(std::hash<std::string>{}(genome.SerializeAsString()) % 10007) / 100.0 +
         trial;
}
inline double FakeFitness(const Genome& genome, int trial) {
  return FakeFitness(GenomeToProto(genome), trial);
}

// A scripted worker. The first task batches it gets are the calibration at
// hello (physics_check.h; one per run of a campaign): it answers those
// honestly whatever the flags below, which apply to the run's tasks, so a
// faulty worker gets admitted first; only `fitness` (its simulator)
// applies to the calibration too.
struct FakeWorker {
  std::string id;
  int capacity = 4;
  double lie = 0;             // added to every fitness it returns
  bool answers_tasks = true;  // false: takes tasks and never answers
  bool alive = true;          // false: answers nothing at all (heartbeats neither)
  // How its simulator differs, if it does: fitness for (genome, trial).
  std::function<double(const v1::Genome&, int)> fitness = [](const v1::Genome& g, int k) {
    return FakeFitness(g, k);
  };
  int tasks_done = 0;  // tasks of the run's batches answered
};

class FakeTransport : public Transport {
 public:
  explicit FakeTransport(FakeClock& clock) : clock_(clock) {}

  // The worker connects: it says hello and grants its capacity as credit.
  void Connect(const WorkerKey& key, FakeWorker worker) {
    v1::Envelope hello;
    v1::Hello* h = hello.mutable_hello();
    h->set_worker_id(worker.id);
    h->set_protocol_version(kProtocolVersion);
    h->set_threads(1);
    h->set_capacity(static_cast<uint32_t>(worker.capacity));
    Push(key, hello);
    v1::Envelope credit;
    credit.mutable_work_request()->set_credit(static_cast<uint32_t>(worker.capacity));
    Push(key, credit);
    workers_[key] = std::move(worker);
  }
  FakeWorker& worker(const WorkerKey& key) { return workers_.at(key); }
  // Every envelope the master sent to a peer, in order.
  const std::vector<v1::Envelope>& sent_to(const WorkerKey& key) { return sent_[key]; }

  const std::string& endpoint() const override { return endpoint_; }
  bool Send(const WorkerKey& key, const v1::Envelope& envelope) override {
    sent_[key].push_back(envelope);
    auto it = workers_.find(key);
    if (it == workers_.end())
      return false;
    Answer(key, it->second, envelope);
    return true;
  }
  // Nothing to read: the time the pool would have waited passes.
  void Wait(std::chrono::milliseconds timeout, int) override {
    if (hold_) {
      if (!hold_()) {
        std::this_thread::sleep_for(std::chrono::microseconds(50));  // real time, not the clock's
        return;
      }
      hold_ = nullptr;
    }
    if (inbox_.empty())
      clock_.Advance(timeout);
  }
  // The clock stands still, whatever the loop waits, until `ready()` says
  // otherwise once (asked on the loop's thread).
  void HoldClockUntil(std::function<bool()> ready) { hold_ = std::move(ready); }
  std::optional<Incoming> Receive() override {
    if (inbox_.empty())
      return std::nullopt;
    Incoming in = std::move(inbox_.front());
    inbox_.pop_front();
    ++counters_.received;
    return in;
  }
  TransportCounters counters() const override { return counters_; }
  bool healthy() const override { return true; }

 private:
  void Push(const WorkerKey& key, v1::Envelope envelope) {
    envelope.set_protocol_version(kProtocolVersion);
    inbox_.push_back({key, std::move(envelope)});
  }
  void Answer(const WorkerKey& key, FakeWorker& worker, const v1::Envelope& envelope) {
    const bool calibration =
        envelope.body_case() == v1::Envelope::kTaskBatch &&
        envelope.task_batch().tasks_size() > 0 &&
        PhysicsCheck::IsCalibrationTask(envelope.task_batch().tasks(0).task_id());
    if (!worker.alive && !calibration)
      return;
    switch (envelope.body_case()) {
      case v1::Envelope::kHeartbeat: {
        v1::Envelope beat;
        beat.mutable_heartbeat();
        Push(key, beat);
        return;
      }
      case v1::Envelope::kTaskBatch: {
        if (!worker.answers_tasks && !calibration)
          return;
        v1::Envelope reply;
        for (const v1::Task& task : envelope.task_batch().tasks()) {
          v1::TaskResult* r = reply.mutable_result_batch()->add_results();
          r->set_task_id(task.task_id());
          r->set_attempt(task.attempt());
          EvaluationResult result;
          result.status = EvalStatus::kOk;
          result.steps = 1;
          result.fitness = worker.fitness(task.genome(), static_cast<int>(task.trial())) +
                           (calibration ? 0 : worker.lie);
          *r->mutable_result() = ResultToProto(result);
          if (!calibration)
            ++worker.tasks_done;
        }
        Push(key, reply);
        return;
      }
      case v1::Envelope::kShutdown: {
        v1::Envelope bye;
        bye.mutable_shutdown()->set_reason("the master ends the run");
        Push(key, bye);
        return;
      }
      default:
        return;
    }
  }

  FakeClock& clock_;
  std::function<bool()> hold_;
  std::string endpoint_ = "fake://master";
  std::map<WorkerKey, FakeWorker> workers_;
  std::map<WorkerKey, std::vector<v1::Envelope>> sent_;
  std::deque<Incoming> inbox_;
  TransportCounters counters_;
};

}  // namespace molecube::testing
