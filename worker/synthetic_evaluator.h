// molecube-worker --synthetic-ms: no physics. For load tests of a
// deployment (a cluster, a container), where what is measured is the
// service, not the simulator.
#pragma once

#include "worker/task_evaluator.h"

namespace molecube {

// Each task sleeps `milliseconds` and gets a pseudo-fitness in [0, 10) from
// its genome's hash, plus 0.125 per trial: deterministic, so a run over
// synthetic workers is reproducible too.
TaskEvaluator SyntheticEvaluator(double milliseconds);

}  // namespace molecube
