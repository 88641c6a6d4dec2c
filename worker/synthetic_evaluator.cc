#include "worker/synthetic_evaluator.h"

#include <chrono>
#include <thread>

#include "common/hash.h"

namespace molecube {

TaskEvaluator SyntheticEvaluator(double milliseconds) {
  return [milliseconds](const Genome& genome, const SimConfig&, int trial) {
    const auto start = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(milliseconds));
    EvaluationResult result;
    result.status = EvalStatus::kOk;
    result.fitness = static_cast<double>(GenomeHash(genome) >> 11) * 0x1.0p-53 * 10.0 +
                     0.125 * static_cast<double>(trial);
    result.wall_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return result;
  };
}

}  // namespace molecube
