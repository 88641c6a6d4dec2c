// The worker process's service: T simulation threads fed from one I/O
// thread that owns the connection to the master. Stateless: everything a
// task needs comes in its batch. The I/O thread heartbeats while
// simulations run, says hello again after every reconnect (the transport
// reconnects with back-off), and gives up when there has been no
// connection for --master-timeout.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "common/evaluation.h"
#include "common/sim_config.h"

namespace molecube {

struct WorkerOptions {
  std::string endpoint;
  int threads = 1;
  int capacity = 0;                    // tasks held at once; 0: threads + 1
  double master_timeout_s = 60;        // no connection to the master this long: exit non-zero
  int heartbeat_ms = 1000;             // how often we say we are alive
  int liveness_ms = 5000;              // a connection without traffic this long is dead: reconnect
  std::optional<double> synthetic_ms;  // load tests: pseudo-fitness after this long, no physics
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

// Serves until the master says the run is over (0), a SIGTERM/SIGINT
// (running tasks finish, queued ones are handed back; 0), or the master is
// gone for good (kWorkerMasterGone).
int RunWorker(const WorkerOptions& options);

// Async-signal-safe: asks a running RunWorker to stop as on SIGTERM.
void RequestWorkerStop();

}  // namespace molecube
