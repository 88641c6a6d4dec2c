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
// dispatcher is the loop that wires them to the transport and the clock
// (dispatcher_peers.cc: its side of the workers, hello to goodbye).
//
// One run (molecube-master): Evaluate drives the loop on the caller's
// thread. A campaign: several runs share the workers (AddRun), each with
// its own simulation config, physics reference and sinks; one thread
// drives the loop (Serve) while each run's thread blocks in its
// evaluator's Evaluate (or Verify), so one run's tasks fill the workers
// while another breeds or checkpoints. Everything but the inbox (batches,
// and the strikes a run's verification found) and a batch's results
// belongs to the loop's thread.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include <google/protobuf/arena.h>

#include "common/check.h"
#include "common/sim_config.h"
#include "common/stop_token.h"
#include "common/clock.h"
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
  // A request (SIGINT, SIGTERM: the process owns the token) makes Evaluate,
  // Verify and Serve throw Interrupted soon after. Null: nothing stops the
  // loop from outside. Must outlive the dispatcher.
  StopToken* stop = nullptr;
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
  int64_t suspects = 0;                // workers this run's verification caught lying
  int64_t calibrations = 0;            // simulations of the calibration set (physics_check.h)
  int64_t other_physics_refused = 0;   // workers refused for other physics
  int64_t other_physics_admitted = 0;  // ... admitted all the same (--accept-any-physics)
};

class Dispatcher : public Evaluator {
 public:
  // Run 0 is options.run_id with `sim`. `clock` must outlive the dispatcher.
  Dispatcher(DispatchOptions options, const SimConfig& sim, std::unique_ptr<Transport> transport,
             const Clock& clock);
  ~Dispatcher() override;

  // Another run on the same workers (a campaign); returns its index. Before
  // any worker joins: each joining worker is calibrated for every run.
  int AddRun(const std::string& run_id, const SimConfig& sim);
  int run_count() const { return static_cast<int>(runs_.size()); }

  const std::string& endpoint() const { return transport_->endpoint(); }
  // Starts `count` local worker processes connected to endpoint().
  struct LocalWorkerSpec {
    std::string executable;  // "": molecube-worker beside this executable
    int threads = 1;
    std::string log_level = "info";
    std::vector<std::string> extra_arguments;  // e.g. {"--synthetic-ms", "50"}
  };
  void StartLocalWorkers(int count, const LocalWorkerSpec& spec);
  // The generation a run's tasks belong to (for the workers' logs).
  void set_generation(int generation, int run = 0) { runs_.at(run)->generation = generation; }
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
  // store keeps them. Called on the thread that evaluates.
  using ResultSink = std::function<void(std::vector<TrialResult>)>;  // theirs to keep
  void set_result_sink(ResultSink sink, int run = 0) {
    runs_.at(run)->result_sink = std::move(sink);
  }
  // Trial results saved before a crash: used instead of simulating. Must
  // outlive the dispatcher's use of it.
  void set_saved_trials(const SavedTrials* saved, int run = 0) { runs_.at(run)->saved = saved; }
  // Called on the loop's thread, about 4 times a second while batches run.
  void set_progress(std::function<void(const DispatchProgress&)> progress) {
    progress_ = std::move(progress);
  }
  // A run's physics reference (physics_check.h): the stored one on
  // resume; without one, the first worker to finish the calibration sets
  // it, and `sink` is told (the run store keeps it), on the loop's thread.
  void set_physics_reference(PhysicsReference reference, int run = 0);
  void set_physics_reference_sink(std::function<void(const PhysicsReference&)> sink, int run = 0) {
    runs_.at(run)->reference_sink = std::move(sink);
  }
  // A worker admitted with other physics (accept_any_physics), for the run
  // store; on the loop's thread.
  using OtherPhysicsSink =
      std::function<void(const std::string& worker_id, const std::string& detail)>;
  void set_other_physics_sink(OtherPhysicsSink sink, int run = 0) {
    runs_.at(run)->other_physics_sink = std::move(sink);
  }
  // Thrown when DispatchOptions::stop is requested.
  struct Interrupted : std::runtime_error {
    Interrupted() : std::runtime_error("interrupted") {}
  };

  // Run 0's batch, driving the loop on this thread.
  std::vector<EvaluationResult> Evaluate(std::span<const Genome> genomes) override;
  // With verify_elites: each trial of each genome again on a worker other
  // than the one that produced it in `first`, then more until two workers
  // agree; a worker whose result two others contradict gets a strike, and
  // after two it is dropped and refused for the rest of the session (in a
  // campaign, by every run: strikes count whichever run found them). Run 0,
  // driving the loop.
  std::vector<EvaluationResult> Verify(std::span<const Genome> genomes,
                                       std::span<const EvaluationResult> first) override;
  struct SuspectEvent {
    std::string worker_id;
    std::string detail;
  };
  // The strikes run `run`'s verification gave since the last call, for its
  // run store; on that run's thread (the one that verifies).
  std::vector<SuspectEvent> TakeSuspectEvents(int run = 0);

  // A campaign's run `run` as an evaluator, for that run's own thread:
  // Evaluate and Verify submit their batches and wait while Serve drives
  // the loop (they throw Interrupted when Serve stops first).
  Evaluator& evaluator(int run) { return runs_.at(run)->evaluator; }
  // Drives the loop on this thread until `until()` (asked between steps)
  // says stop. On an interruption or failure every waiting evaluator is
  // released with Interrupted, and the exception goes on from here.
  void Serve(const std::function<bool()>& until);
  // Wakes Serve's loop at once (something `until` reads has changed).
  void Wake();
  // Releases every waiting evaluator with Interrupted, and any that comes
  // later: the campaign is ending (a run failed).
  void Abandon() { FailAll(); }

  // Tells every worker the run is over and stops local workers.
  void Shutdown(const std::string& reason);
  // The pool's counters (as of the loop's last step) with run `run`'s own.
  DispatchTotals totals(int run = 0) const;
  // Connected workers, as of the loop's last step.
  int workers() const { return connected_.load(); }
  // Every worker seen in this session, for the dashboard (worker_tally.h);
  // on the loop's thread, or once it has stopped.
  std::vector<WorkerRow> worker_rows() const { return tally_.Rows(); }

 private:
  class RunEvaluator : public Evaluator {
   public:
    RunEvaluator(Dispatcher& dispatcher, int run) : dispatcher_(dispatcher), run_(run) {}
    std::vector<EvaluationResult> Evaluate(std::span<const Genome> genomes) override {
      MOLECUBE_CHECK(dispatcher_.served_, "a campaign's run evaluates while Serve drives the loop");
      return dispatcher_.EvaluateRun(run_, genomes);
    }
    std::vector<EvaluationResult> Verify(std::span<const Genome> genomes,
                                         std::span<const EvaluationResult> first) override {
      MOLECUBE_CHECK(dispatcher_.served_, "a campaign's run verifies while Serve drives the loop");
      return dispatcher_.VerifyRun(run_, genomes, first);
    }

   private:
    Dispatcher& dispatcher_;
    int run_;
  };
  // What belongs to one run: its config, physics check, sinks, counters.
  struct Run {
    Run(Dispatcher& dispatcher, int index, std::string id, const SimConfig& sim);
    std::string run_id;
    v1::SimConfig sim_proto;
    uint64_t sim_hash;
    TrialSpec trials;
    PhysicsCheck physics;
    size_t calibration_offset = 0;  // its items' place in a peer's calibration
    std::atomic<int> generation{0};
    ResultSink result_sink;
    const SavedTrials* saved = nullptr;
    std::function<void(const PhysicsReference&)> reference_sink;
    OtherPhysicsSink other_physics_sink;
    std::atomic<int64_t> simulations{0};
    std::atomic<int64_t> deduplicated{0};
    std::atomic<int64_t> reused{0};
    std::atomic<int64_t> verifications{0};
    // Its verification's strikes, on the run's thread: not yet in its store,
    // and the distinct workers (their count read from any thread).
    std::vector<SuspectEvent> suspect_events;
    std::set<std::string> suspect_workers;
    std::atomic<int64_t> suspects{0};
    RunEvaluator evaluator;
  };
  // A batch of simulations in flight, from one run.
  struct Batch {
    int run = 0;
    int generation = 0;
    std::vector<TrialTask> tasks;
    std::vector<std::vector<std::string>> excluded;
    // One message per genome for all its trials, on the batch's arena (a
    // generation's worth of small messages, freed at once).
    google::protobuf::Arena arena;
    std::vector<v1::Genome*> genomes;
    std::vector<size_t> genome_of;  // per task: its genome in `genomes`
    uint64_t first_id = 0;          // set when the loop takes it in
    SteadyTime start{};
    // Under results_mutex_: written by the loop, read by the waiter.
    std::vector<std::optional<EvaluationResult>> results;
    std::vector<size_t> fresh;  // accepted, not handed to the result sink yet
    int done = 0;
    bool complete() const { return done == static_cast<int>(tasks.size()); }
  };

  std::vector<EvaluationResult> EvaluateRun(int run, std::span<const Genome> genomes);
  std::vector<EvaluationResult> VerifyRun(int run, std::span<const Genome> genomes,
                                          std::span<const EvaluationResult> first);
  // Simulates the tasks, one result per task in their order; `excluded`
  // names, per task, the workers it must not go to. keep: hand results to
  // the run's result sink as they come. Drives the loop unless Serve does.
  std::vector<EvaluationResult> RunBatch(int run, const std::vector<TrialTask>& tasks,
                                         std::vector<std::vector<std::string>> excluded, bool keep);
  void Submit(std::shared_ptr<Batch> batch);
  void TakeSubmissions();
  void TakeStrikes();  // from the strike inbox to Suspect
  void FailAll();
  void Flush(const std::shared_ptr<Batch>& batch, std::unique_lock<std::mutex>& lock);
  Batch* BatchOf(uint64_t task_id);
  // One turn of the loop: send, wait up to 20 ms, receive, tick.
  void Step();
  void Refresh();  // the counters other threads read
  void ReportProgress();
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
  std::vector<std::unique_ptr<Run>> runs_;
  size_t calibration_items_ = 0;  // over every run
  std::unique_ptr<Transport> transport_;
  const Clock& clock_;
  Scheduler scheduler_;
  PeerRegistry peers_;
  WorkerTally tally_;
  std::unique_ptr<LocalWorkers> local_;
  uint64_t next_task_id_ = 1;
  // The batches the loop serves, by first task id.
  std::map<uint64_t, std::shared_ptr<Batch>> open_;
  std::atomic<bool> served_{false};     // Serve drives the loop (from its first call on)
  std::atomic<bool> abandoned_{false};  // FailAll: no batch will be served any more
  std::mutex inbox_mutex_;
  std::vector<std::shared_ptr<Batch>> inbox_;  // submitted, not taken in yet
  // Strikes a campaign's run found on its thread, for the loop's Suspect.
  std::vector<SuspectEvent> strike_inbox_;
  std::mutex results_mutex_;
  std::condition_variable results_cv_;
  SteadyTime last_tick_{};
  SteadyTime last_heartbeat_{};
  SteadyTime last_progress_{};
  SteadyTime last_result_{};
  int64_t simulations_ = 0;  // every run's, for the "no result" warning
  int64_t last_simulations_ = 0;
  std::function<void(const DispatchProgress&)> progress_;
  int wake_fd_ = -1;
  int64_t calibrations_ = 0;
  int64_t other_physics_refused_ = 0;
  int64_t other_physics_admitted_ = 0;
  // What totals() and workers() read from other threads.
  mutable std::mutex refresh_mutex_;
  DispatchTotals pool_;
  std::atomic<int> connected_{0};
};

}  // namespace molecube
