// The master's workers as one pool, shared by the runs it serves (one for
// molecube-master, several for a campaign). Its loop ships the runs'
// batches (batch.h) to the workers over a Transport, one task per trial,
// while it heartbeats, drops silent workers, re-dispatches lost or late
// tasks, supervises local workers and shows progress. The rules live in
// parts with one concern each, all testable without sockets: which task
// goes where (scheduler.h), who is connected and trusted
// (peer_registry.h), what verification concludes (verification.h), and
// whether a new worker simulates a run's physics (physics_check.h);
// worker_pool_peers.cc is the pool's side of the workers, hello to goodbye.
//
// One driving mode: Serve runs the loop on the calling thread, while each
// run's thread submits batches through its RunQueue (run_queue.h) and
// waits for their results. Everything but the inbox (batches, and the
// strikes a run's verification found), the batches' results and the
// figures other threads read belongs to the loop's thread.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "common/clock.h"
#include "common/mutex.h"
#include "common/sim_config.h"
#include "common/stop_token.h"
#include "master/dispatch/batch.h"
#include "master/dispatch/local_workers.h"
#include "master/dispatch/peer_registry.h"
#include "master/dispatch/physics_check.h"
#include "master/dispatch/scheduler.h"
#include "master/dispatch/transport.h"
#include "master/dispatch/worker_tally.h"

namespace molecube {

struct DispatchOptions {
  std::string run_id;
  std::chrono::milliseconds heartbeat{1000};
  std::chrono::milliseconds liveness{5000};  // a worker silent this long is gone
  SchedulerOptions scheduler;
  // --verify-elites: a run's queue re-evaluates its kept individuals on
  // other workers and arbitrates (RunQueue::Verify).
  bool verify_elites = false;
  // --accept-any-physics: a worker whose calibration differs from the run's
  // physics reference is admitted (with a warning) instead of refused.
  bool accept_any_physics = false;
  // A request (SIGINT, SIGTERM: the process owns the token) makes Serve
  // throw Interrupted soon after, and releases every waiting run. Null:
  // nothing stops the loop from outside. Must outlive the pool, which
  // waits on its wake fd.
  StopToken* stop = nullptr;
};

// What a progress display needs, while batches run.
struct DispatchProgress {
  int done = 0;           // results in for the open batches
  int total = 0;          // their simulations: trials of distinct genomes
  double per_second = 0;  // results per second, since the oldest open batch began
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

class WorkerPool {
 public:
  // Run 0 is options.run_id with `sim`. `clock` must outlive the pool.
  WorkerPool(DispatchOptions options, const SimConfig& sim, std::unique_ptr<Transport> transport,
             const Clock& clock);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Another run on the same workers (a campaign); returns its index. Before
  // any worker joins: each joining worker is calibrated for every run.
  int AddRun(const std::string& run_id, const SimConfig& sim);
  int run_count() const { return static_cast<int>(runs_.size()); }
  const DispatchOptions& options() const { return options_; }

  const std::string& endpoint() const { return transport_->endpoint(); }
  // Starts `count` local worker processes connected to endpoint().
  void StartLocalWorkers(int count, const LocalWorkerSpec& spec);
  // The generation a run's tasks belong to (for the workers' logs).
  void set_generation(int generation, int run) { runs_.at(run)->generation = generation; }
  // Called on the loop's thread, about 4 times a second while batches run.
  void set_progress(std::function<void(const DispatchProgress&)> progress) {
    progress_ = std::move(progress);
  }
  // A run's physics reference (physics_check.h): the stored one on
  // resume; without one, the first worker to finish the calibration sets
  // it, and `sink` is told (the run store keeps it), on the loop's thread.
  void set_physics_reference(PhysicsReference reference, int run);
  void set_physics_reference_sink(std::function<void(const PhysicsReference&)> sink, int run) {
    runs_.at(run)->reference_sink = std::move(sink);
  }
  // A worker admitted with other physics (accept_any_physics), for the run
  // store; on the loop's thread.
  using OtherPhysicsSink =
      std::function<void(const std::string& worker_id, const std::string& detail)>;
  void set_other_physics_sink(OtherPhysicsSink sink, int run) {
    runs_.at(run)->other_physics_sink = std::move(sink);
  }

  // --- any thread ---
  // Hands a batch to the loop; its results come into it. Throws Interrupted
  // once the pool has been abandoned.
  void Submit(std::shared_ptr<Batch> batch) MOLECUBE_EXCLUDES(inbox_mutex_);
  // A run's verification strikes, for the loop to count (and ban) before it
  // takes that run's next batch.
  void PostStrikes(std::vector<SuspectEvent> strikes) MOLECUBE_EXCLUDES(inbox_mutex_);
  // Batches submitted so far, by every run.
  int64_t submitted() const { return submitted_.load(); }
  // Wakes the loop at once (something Serve's `until` reads has changed).
  void Wake();
  // Releases every waiting run with Interrupted, and any that submits
  // later: the pool serves no more (a run failed, or the loop stopped).
  // On the loop's thread, or when no Serve runs (it reads the open batches).
  void Abandon() MOLECUBE_EXCLUDES(inbox_mutex_);
  // The pool's counters with run `run`'s simulations, and the connected
  // workers, as of the loop's last step.
  DispatchTotals totals(int run) const MOLECUBE_EXCLUDES(figures_mutex_);
  int workers() const { return connected_.load(); }
  // Every worker seen in this session, for the dashboard (worker_tally.h),
  // as of a quarter second ago at most, and exact once Serve returns.
  std::vector<WorkerRow> worker_rows() const MOLECUBE_EXCLUDES(figures_mutex_);

  // --- the loop's thread ---
  // Drives the loop on this thread until `until()` (asked between steps)
  // says stop. On a stop request or a failure every waiting run is
  // released (Abandon), and the exception (Interrupted for a stop) goes on
  // from here.
  void Serve(const std::function<bool()>& until);
  // Tells every worker the run is over and stops local workers; after Serve.
  void Shutdown(const std::string& reason);

 private:
  // What the pool keeps of one run: its config, physics check, sinks.
  struct Run {
    Run(std::string id, const SimConfig& sim);
    std::string run_id;
    v1::SimConfig sim_proto;
    uint64_t sim_hash;
    PhysicsCheck physics;
    size_t calibration_offset = 0;  // its items' place in a peer's calibration
    std::atomic<int> generation{0};
    std::function<void(const PhysicsReference&)> reference_sink;
    OtherPhysicsSink other_physics_sink;
    std::atomic<int64_t> simulations{0};
  };

  void TakeSubmissions() MOLECUBE_EXCLUDES(inbox_mutex_);
  void TakeStrikes() MOLECUBE_EXCLUDES(inbox_mutex_);
  Batch* BatchOf(uint64_t task_id);
  // One turn of the loop: send, wait up to 20 ms, receive, tick.
  void Step();
  void WatchForNoResults();
  void Refresh() MOLECUBE_EXCLUDES(figures_mutex_);      // the counters other threads read
  void RefreshRows() MOLECUBE_EXCLUDES(figures_mutex_);  // ... and the worker table
  void ReportProgress();
  void Suspect(const std::string& worker_id, const std::string& detail);
  void Poll(std::chrono::milliseconds timeout);
  void Handle(const Transport::Incoming& in);
  void OnHello(const WorkerKey& peer, const v1::Hello& hello);
  void OnResults(const WorkerKey& peer, const v1::ResultBatch& batch);
  void Accept(const WorkerKey& peer, const v1::TaskResult& r);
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
  SteadyTime last_tick_{};
  SteadyTime last_heartbeat_{};
  SteadyTime last_progress_{};
  SteadyTime last_rows_{};
  SteadyTime last_result_{};
  int64_t simulations_ = 0;  // every run's, for the "no result" warning
  int64_t last_simulations_ = 0;
  std::function<void(const DispatchProgress&)> progress_;
  // options_.stop, or a token of its own that nothing requests; the loop
  // waits on its wake fd (a submission, Wake and a stop request write it).
  std::unique_ptr<StopToken> own_stop_;
  StopToken& stop_;
  int64_t calibrations_ = 0;
  int64_t other_physics_refused_ = 0;
  int64_t other_physics_admitted_ = 0;

  Mutex inbox_mutex_;
  std::vector<std::shared_ptr<Batch>> inbox_ MOLECUBE_GUARDED_BY(inbox_mutex_);
  std::vector<SuspectEvent> strike_inbox_ MOLECUBE_GUARDED_BY(inbox_mutex_);
  // Once set, no batch is served any more; batches submitted after are refused.
  bool abandoned_ MOLECUBE_GUARDED_BY(inbox_mutex_) = false;

  mutable Mutex figures_mutex_;
  DispatchTotals figures_ MOLECUBE_GUARDED_BY(figures_mutex_);
  std::vector<WorkerRow> rows_ MOLECUBE_GUARDED_BY(figures_mutex_);
  std::atomic<int> connected_{0};
  std::atomic<int64_t> submitted_{0};
};

// One run's way to drive the pool: `run` (a search, or a test's batches)
// on a thread of its own while this thread drives the loop until it
// returns. A stop request or a failure of the loop releases `run` with
// Interrupted, and the loop's exception goes on from here; an exception of
// `run` ends the loop and goes on from here.
void ServeWhile(WorkerPool& pool, const std::function<void()>& run);

}  // namespace molecube
