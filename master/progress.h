// What a person watching a run sees: on a terminal, one live line that is
// redrawn in place (simulations done of total, rate, ETA, workers, best so
// far); always, one log line per finished generation. Thread-safe: the
// pool's loop thread updates the line while the run's thread ends a
// generation.
#pragma once

#include <chrono>
#include <optional>

#include "common/mutex.h"
#include "master/dispatch/worker_pool.h"
#include "master/evolution/statistics.h"

namespace molecube {

class Progress {
 public:
  // live: draw the live line (stderr is a terminal). trials: simulations
  // per evaluation (SimConfig::trials).
  Progress(bool live, int generations, int population, int kept, int trials);

  // During a generation.
  void Update(int generation, const DispatchProgress& now) MOLECUBE_EXCLUDES(mutex_);
  // After a generation: clears the live line and logs the generation's figures.
  void GenerationDone(const GenerationStats& stats, const DispatchTotals& totals,
                      double wall_seconds) MOLECUBE_EXCLUDES(mutex_);
  void Clear() MOLECUBE_EXCLUDES(mutex_);

 private:
  void ClearLocked() MOLECUBE_REQUIRES(mutex_);

  const bool live_;
  const int generations_;
  const int population_;
  const int kept_;
  const int trials_;
  Mutex mutex_;
  bool drawn_ MOLECUBE_GUARDED_BY(mutex_) = false;
  std::optional<double> best_ MOLECUBE_GUARDED_BY(mutex_);
  double rate_ MOLECUBE_GUARDED_BY(mutex_) = 0;  // results per second, smoothed over generations
  int64_t requeued_before_ MOLECUBE_GUARDED_BY(mutex_) = 0;
  int64_t simulations_before_ MOLECUBE_GUARDED_BY(mutex_) = 0;
};

}  // namespace molecube
