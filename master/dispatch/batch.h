// A batch of simulations in flight: what a run's queue (run_queue.h)
// submits to the worker pool (worker_pool.h) and waits on. The pool's loop
// thread fills the results in; the run's thread waits for them and hands
// the fresh ones to its result sink as they come. The parts fixed at
// submission are read by both without a lock; the results and their count
// are under the batch's own mutex.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <google/protobuf/arena.h>

#include "common/clock.h"
#include "common/evaluation.h"
#include "common/mutex.h"
#include "master/dispatch/deduplicator.h"
#include "molecube/v1/genome.pb.h"

namespace molecube {

// Thrown to a run's thread waiting on the pool when the pool stops first:
// the stop token was requested (SIGINT, SIGTERM), or the pool was abandoned.
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

// A strike that a run's verification gave a worker (verification.h).
struct SuspectEvent {
  std::string worker_id;
  std::string detail;
};

struct Batch {
  // Set by the run before submission, then read-only.
  int run = 0;
  std::vector<TrialTask> tasks;
  std::vector<std::vector<std::string>> excluded;  // per task; the pool takes it at intake
  // One message per genome for all its trials, on the batch's arena (a
  // generation's worth of small messages, freed at once).
  google::protobuf::Arena arena;
  std::vector<v1::Genome*> genomes;
  std::vector<size_t> genome_of;  // per task: its genome in `genomes`

  // The pool's loop thread alone, set when it takes the batch in.
  int generation = 0;  // the run's, for the workers' logs
  uint64_t first_id = 0;
  SteadyTime start{};

  Mutex mutex;
  CondVar changed;  // a result came in, or the pool gave up on the batch
  std::vector<std::optional<EvaluationResult>> results MOLECUBE_GUARDED_BY(mutex);
  std::vector<size_t> fresh MOLECUBE_GUARDED_BY(mutex);  // accepted, not given to the sink yet
  int done MOLECUBE_GUARDED_BY(mutex) = 0;
  bool abandoned MOLECUBE_GUARDED_BY(mutex) = false;  // the pool stopped before it completed

  bool complete() const MOLECUBE_REQUIRES(mutex) { return done == static_cast<int>(tasks.size()); }
};

}  // namespace molecube
