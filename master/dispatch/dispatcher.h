// The evaluator of the real service: ships a generation's genomes to the
// workers over a Transport, one task per trial of each genome
// (SimConfig::trials), and waits for every result, while it heartbeats,
// drops silent workers, re-dispatches lost or late tasks, supervises local
// workers and shows progress; a genome's result is the aggregate of its
// trials. The rules live in parts with one concern each, all testable
// without sockets: which task goes where (scheduler.h), who is connected
// and trusted (peer_registry.h), which simulations a batch needs
// (deduplicator.h), what verification concludes (verification.h), and
// whether a new worker simulates the run's physics (physics_check.h). The
// dispatcher is the loop that wires them to the transport and the clock.
// Single-threaded: everything happens in Evaluate's loop.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "common/sim_config.h"
#include "master/dispatch/clock.h"
#include "master/dispatch/deduplicator.h"
#include "master/dispatch/local_workers.h"
#include "master/dispatch/peer_registry.h"
#include "master/dispatch/physics_check.h"
#include "master/dispatch/scheduler.h"
#include "master/dispatch/transport.h"
#include "master/dispatch/worker_tally.h"
#include "master/evolution/evaluator.h"

namespace molecube {

struct DispatchOptions {
  std::string run_id;
  std::chrono::milliseconds heartbeat{1000};
  std::chrono::milliseconds liveness{5000};  // a worker silent this long is gone
  SchedulerOptions scheduler;
  // --verify-elites: Verify re-evaluates on other workers and arbitrates.
  bool verify_elites = false;
  // --accept-any-physics: a worker whose calibration differs from the run's
  // physics reference is admitted (with a warning) instead of refused.
  bool accept_any_physics = false;
};

// What a progress display needs, while a batch runs.
struct DispatchProgress {
  int done = 0;           // results in for this batch
  int total = 0;          // simulations of this batch: trials of distinct genomes
  double per_second = 0;  // results per second, this batch
  int workers = 0;        // connected workers
};

struct DispatchTotals {
  int64_t simulations = 0;   // accepted results (trials of distinct genomes simulated)
  int64_t deduplicated = 0;  // genomes that shared a twin's simulations
  int64_t reused = 0;        // trial results saved before a crash, not simulated again
  SchedulerCounters scheduler;
  TransportCounters transport;
  int local_restarts = 0;
  int64_t verifications = 0;           // simulations run to verify results
  int64_t suspects = 0;                // workers caught contradicting others
  int64_t calibrations = 0;            // simulations of the calibration set (physics_check.h)
  int64_t other_physics_refused = 0;   // workers refused for other physics
  int64_t other_physics_admitted = 0;  // ... admitted all the same (--accept-any-physics)
};

class Dispatcher : public Evaluator {
 public:
  // `clock` must outlive the dispatcher.
  Dispatcher(DispatchOptions options, const SimConfig& sim, std::unique_ptr<Transport> transport,
             const Clock& clock);
  ~Dispatcher() override;

  const std::string& endpoint() const { return transport_->endpoint(); }
  // Starts `count` local worker processes connected to endpoint().
  struct LocalWorkerSpec {
    std::string executable;  // "": molecube-worker beside this executable
    int threads = 1;
    std::string log_level = "info";
    std::vector<std::string> extra_arguments;  // e.g. {"--synthetic-ms", "50"}
  };
  void StartLocalWorkers(int count, const LocalWorkerSpec& spec);
  void set_generation(int generation) { generation_ = generation; }
  // One simulation's result: a trial of a genome.
  struct TrialResult {
    const Genome* genome;
    int trial;
    EvaluationResult result;
  };
  // Trial results as they arrive (every 250 ms, and at the end of each
  // batch), so a crash mid-generation loses at most the last 250 ms: the run
  // store keeps them.
  using ResultSink = std::function<void(const std::vector<TrialResult>&)>;
  void set_result_sink(ResultSink sink) { result_sink_ = std::move(sink); }
  // Trial results saved before a crash: used instead of simulating. Must
  // outlive the dispatcher's use of it.
  void set_saved_trials(const SavedTrials* saved) { saved_ = saved; }
  void set_progress(std::function<void(const DispatchProgress&)> progress) {
    progress_ = std::move(progress);
  }
  // The run's physics reference (physics_check.h): the stored one on
  // resume; without one, the first worker to finish the calibration sets
  // it, and `sink` is told (the run store keeps it).
  void set_physics_reference(PhysicsReference reference);
  void set_physics_reference_sink(std::function<void(const PhysicsReference&)> sink) {
    reference_sink_ = std::move(sink);
  }
  // A worker admitted with other physics (accept_any_physics), for the run store.
  using OtherPhysicsSink =
      std::function<void(const std::string& worker_id, const std::string& detail)>;
  void set_other_physics_sink(OtherPhysicsSink sink) { other_physics_sink_ = std::move(sink); }
  // Set from a signal handler: Evaluate throws Interrupted soon after.
  static void RequestStop();
  struct Interrupted : std::runtime_error {
    Interrupted() : std::runtime_error("interrupted") {}
  };

  std::vector<EvaluationResult> Evaluate(std::span<const Genome> genomes) override;
  // With verify_elites: each trial of each genome again on a worker other
  // than the one that produced it in `first`, then more until two workers
  // agree; a worker whose
  // result two others contradict gets a strike, and after two it is dropped
  // and refused for the rest of the run.
  std::vector<EvaluationResult> Verify(std::span<const Genome> genomes,
                                       std::span<const EvaluationResult> first) override;
  struct SuspectEvent {
    std::string worker_id;
    std::string detail;
  };
  // The strikes since the last call, for the run store.
  std::vector<SuspectEvent> TakeSuspectEvents();

  // Tells every worker the run is over and stops local workers.
  void Shutdown(const std::string& reason);
  DispatchTotals totals() const;
  int workers() const { return scheduler_.worker_count(); }
  // Every worker seen in this session, for the dashboard (worker_tally.h).
  std::vector<WorkerRow> worker_rows() const { return tally_.Rows(); }

 private:
  // Simulates the tasks, one result per task in their order; `excluded`
  // names, per task, the workers it must not go to. keep: hand results to
  // the result sink as they come.
  std::vector<EvaluationResult> RunBatch(const std::vector<TrialTask>& tasks,
                                         std::vector<std::vector<std::string>> excluded, bool keep);
  void FlushResults();
  void ReportProgress(SteadyTime start);
  void Suspect(const std::string& worker_id, const std::string& detail);
  void Poll(std::chrono::milliseconds timeout);
  void Handle(const Transport::Incoming& in);
  void OnHello(const WorkerKey& peer, const v1::Hello& hello);
  void OnResults(const WorkerKey& peer, const v1::ResultBatch& batch);
  void OnGoodbye(const WorkerKey& peer, const v1::Shutdown& bye);
  void StartCalibration(const WorkerKey& key, PeerRegistry::Peer& peer);
  void OnCalibrationResult(const WorkerKey& key, const v1::TaskResult& r);
  void FinishCalibration(const WorkerKey& key, PeerRegistry::Peer& peer);
  void Admit(const WorkerKey& key, PeerRegistry::Peer& peer);
  void Forget(const WorkerKey& peer, const std::string& why);
  void Tick();  // heartbeats, liveness, deadlines, local workers
  void SendAssignments();
  void SendError(const WorkerKey& peer, v1::Error::Code code, const std::string& reason);

  DispatchOptions options_;
  v1::SimConfig sim_proto_;
  uint64_t sim_hash_;
  TrialSpec trials_;
  std::unique_ptr<Transport> transport_;
  const Clock& clock_;
  Scheduler scheduler_;
  PeerRegistry peers_;
  WorkerTally tally_;
  std::unique_ptr<LocalWorkers> local_;
  int generation_ = 0;
  uint64_t next_task_id_ = 1;
  // The batch in flight: its tasks, their genomes as protos (one per genome
  // for all its trials), their results.
  struct InFlight {
    std::vector<TrialTask> tasks;
    std::vector<v1::Genome> genomes;
    std::vector<size_t> genome_of;  // per task: its genome in `genomes`
    std::vector<std::optional<EvaluationResult>> results;
    std::vector<bool> flushed;  // handed to the result sink
    uint64_t first_id = 0;
  } batch_;
  SteadyTime last_tick_{};
  SteadyTime last_heartbeat_{};
  SteadyTime last_progress_{};
  int64_t simulations_ = 0;
  int64_t deduplicated_ = 0;
  int64_t verifications_ = 0;
  int64_t reused_ = 0;
  std::function<void(const DispatchProgress&)> progress_;
  int wake_fd_ = -1;
  ResultSink result_sink_;
  const SavedTrials* saved_ = nullptr;
  std::vector<SuspectEvent> suspects_;
  PhysicsCheck physics_;
  std::function<void(const PhysicsReference&)> reference_sink_;
  OtherPhysicsSink other_physics_sink_;
  int64_t calibrations_ = 0;
  int64_t other_physics_refused_ = 0;
  int64_t other_physics_admitted_ = 0;
};

}  // namespace molecube
