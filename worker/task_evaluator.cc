#include "worker/task_evaluator.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "worker/sim/simulator.h"

namespace molecube {

TaskEvaluator SimulatorEvaluator() {
  return [](const Genome& genome, const SimConfig& sim, int trial) {
    try {
      return sim::Evaluate(genome, sim, trial);
    } catch (const std::exception& e) {
      spdlog::error("the simulator threw: {}", e.what());
      EvaluationResult result;
      result.status = EvalStatus::kUnstable;
      result.reason = fmt::format("simulator error: {}", e.what());
      return result;
    }
  };
}

}  // namespace molecube
