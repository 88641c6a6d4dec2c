// What only the running master knows, for the dashboard: the generation in
// progress, the rate, the ETA, the workers. The run's thread publishes a
// snapshot (a copy, under a mutex held for the copy only); the HTTP threads
// read copies and wait for the next one. Everything else the dashboard shows
// comes from run.db, read-only, the same for a live run and a finished one.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "common/mutex.h"
#include "master/dispatch/worker_tally.h"

namespace molecube {

// A run's figures; a campaign's (DashboardOptions::campaign) use the same
// fields for the whole campaign: done and total count runs, `running` the
// runs evolving now, and the rate and the ETA are the campaign's.
struct LiveSnapshot {
  std::string state = "starting";  // starting, pending, running, finished, interrupted, failed
  int generation = 0;              // the generation in progress (or the last one, at the end)
  int done = 0;                    // its simulations done, of `total`
  int total = 0;
  int running = 0;          // a campaign's: runs evolving now
  double per_second = 0;    // simulations per second, this generation
  double eta_seconds = -1;  // until the stop generation; -1: not known yet
  int workers = 0;          // connected
  std::vector<WorkerRow> worker_rows;
  uint64_t version = 0;  // Publish numbers the snapshots
};

class LiveStatus {
 public:
  void Publish(LiveSnapshot snapshot);
  LiveSnapshot Get() const;
  // Blocks until a snapshot newer than `version` is published, `timeout`
  // passes or Stop() is called; false when stopped.
  bool WaitNewer(uint64_t version, std::chrono::milliseconds timeout) const;
  // Sleeps `duration` unless Stop() is called meanwhile; false when stopped.
  bool Pause(std::chrono::milliseconds duration) const;
  // Wakes every waiter for good (the master is shutting the server down).
  void Stop();

 private:
  mutable Mutex mutex_;
  mutable CondVar changed_;
  LiveSnapshot snapshot_ MOLECUBE_GUARDED_BY(mutex_);
  bool stopped_ MOLECUBE_GUARDED_BY(mutex_) = false;
};

}  // namespace molecube
