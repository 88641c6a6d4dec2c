// The worker process's service: T simulation threads fed from one I/O
// thread that owns the connection to the master. Stateless: everything a
// task needs comes in its batch. The I/O thread heartbeats while
// simulations run, says hello again after every reconnect (the transport
// reconnects with back-off), and gives up when there has been no
// connection for --master-timeout.
//
// WorkerService is the protocol over seams: a WorkerTransport, a Clock, a
// TaskEvaluator and a StopToken, all passed in, so its unit tests run it
// over an in-process fake master (tests/worker/service_test.cc). RunWorker
// wires the real ones (ZeroMQ, the steady clock, the simulator).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/clock.h"
#include "common/evaluation.h"
#include "common/sim_config.h"
#include "common/stop_token.h"
#include "worker/job_queue.h"
#include "worker/task_evaluator.h"
#include "worker/transport.h"

namespace molecube {

struct WorkerOptions {
  std::string endpoint;
  int threads = 1;
  int capacity = 0;                    // tasks held at once; 0: threads + 1
  double master_timeout_s = 60;        // no connection to the master this long: exit non-zero
  int heartbeat_ms = 1000;             // how often we say we are alive
  int liveness_ms = 5000;              // a connection without traffic this long is dead: reconnect
  std::optional<double> synthetic_ms;  // load tests: SyntheticEvaluator instead of the simulator
  std::string curve_secret_file;       // this worker's key pair (CURVE); "" for plain TCP
  std::string master_key_file;         // the master's public key (CURVE)
  // Rewritten every heartbeat with "connected" or "disconnected" and the
  // time: liveness and readiness probes read it (deploy/k8s). "": none.
  std::string health_file;
  // Test-only builds change the worker through these (molecube-worker sets
  // neither): applied to every result, with its task id, before it is sent
  // (molecube-test-lying-worker), and to every sim config the master sends
  // before anything is simulated under it (molecube-test-other-physics-worker).
  std::function<void(uint64_t task_id, EvaluationResult&)> result_filter;
  std::function<void(SimConfig&)> sim_config_filter;
};

// Exit codes of RunWorker (and molecube-worker).
inline constexpr int kWorkerOk = 0;            // told to stop, or signalled
inline constexpr int kWorkerMasterGone = 3;    // no master within master_timeout_s
inline constexpr int kWorkerWrongVersion = 4;  // the master speaks another protocol
inline constexpr int kWorkerOtherPhysics = 5;  // the master found other physics here

class WorkerService {
 public:
  // `transport`, `clock` and `stop` (null: only the master stops it) must
  // outlive the service. Starts the simulation threads.
  WorkerService(const WorkerOptions& options, WorkerTransport& transport, const Clock& clock,
                TaskEvaluator evaluate, StopToken* stop);
  // Closes the queue and joins the simulation threads.
  ~WorkerService();
  WorkerService(const WorkerService&) = delete;
  WorkerService& operator=(const WorkerService&) = delete;

  // Serves until the master says the run is over (0), a stop request
  // (running tasks finish, queued ones are handed back; 0), or the master
  // is gone for good (kWorkerMasterGone), or refuses this worker
  // (kWorkerWrongVersion, kWorkerOtherPhysics).
  int Run();

  const std::string& worker_id() const { return worker_id_; }

 private:
  struct KnownConfig {
    std::shared_ptr<const SimConfig> config;
    std::string error;
  };

  void SimulationLoop();
  EvaluationResult EvaluateJob(const Job& job) const;
  void WatchConnection();
  void SayHello();
  void GrantFreeCredit();
  std::optional<int> Handle(const v1::Envelope& envelope);
  std::optional<int> HandleError(const v1::Error& error);
  void AcceptTasks(const v1::TaskBatch& batch);
  void FlushResults();
  void WriteHealth();
  void SendHeartbeat();
  void BeginStop();
  int FinishStop();
  std::optional<int> CheckMaster();

  const WorkerOptions options_;
  const int capacity_;
  const std::string worker_id_;
  WorkerTransport& transport_;
  const Clock& clock_;
  const TaskEvaluator evaluate_;
  // `stop`, or a token of its own that nothing requests; the I/O thread
  // waits on its wake fd (a finished job and a stop request write it).
  const std::unique_ptr<StopToken> own_stop_;
  StopToken& stop_;
  JobQueue jobs_;
  std::vector<std::thread> threads_;
  // The rest belongs to the I/O thread (Run).
  std::map<uint64_t, KnownConfig> configs_;
  std::vector<Job> returned_;
  bool shutdown_by_master_ = false;
  bool stopping_ = false;
  SteadyTime last_heartbeat_{};
  int connections_greeted_ = 0;
  bool was_connected_ = false;
};

// The worker over ZeroMQ to options.endpoint, with the simulator (or the
// synthetic evaluator for options.synthetic_ms). Throws InputError for an
// unreadable key file or a half-given CURVE setup. Returns Run's code.
int RunWorker(const WorkerOptions& options, StopToken* stop);

}  // namespace molecube
