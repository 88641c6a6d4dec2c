// How the worker turns one task into a result: a genome, the sim config it
// came with, and the trial. The service calls it on its simulation threads,
// so it must be safe to call from several at once.
#pragma once

#include <functional>

#include "common/evaluation.h"
#include "common/genome.h"
#include "common/sim_config.h"

namespace molecube {

using TaskEvaluator =
    std::function<EvaluationResult(const Genome& genome, const SimConfig& sim, int trial)>;

// The simulator (sim::Evaluate). A simulator that throws, which it does not
// do on any genome, gives an UNSTABLE result with the message, logged.
TaskEvaluator SimulatorEvaluator();

}  // namespace molecube
