// What a person watching a run sees: on a terminal, one live line that is
// redrawn in place (simulations done of total, rate, ETA, workers, best so
// far); always, one log line per finished generation.
#pragma once

#include <chrono>
#include <optional>

#include "master/dispatch/dispatcher.h"
#include "master/evolution/statistics.h"

namespace molecube {

class Progress {
 public:
  // live: draw the live line (stderr is a terminal). trials: simulations
  // per evaluation (SimConfig::trials).
  Progress(bool live, int generations, int population, int kept, int trials);

  // During a generation.
  void Update(int generation, const DispatchProgress& now);
  // After a generation: clears the live line and logs the generation's figures.
  void GenerationDone(const GenerationStats& stats, const DispatchTotals& totals,
                      double wall_seconds);
  void Clear();

 private:
  bool live_;
  int generations_;
  int population_;
  int kept_;
  int trials_;
  bool drawn_ = false;
  std::optional<double> best_;
  double rate_ = 0;  // results per second, smoothed over generations
  int64_t requeued_before_ = 0;
  int64_t simulations_before_ = 0;
};

}  // namespace molecube
