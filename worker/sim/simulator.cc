#include "worker/sim/simulator.h"

#include <chrono>

#include "common/trials.h"
#include "worker/sim/episode.h"

namespace molecube::sim {

PreparedCreature Prepare(const Genome& genome, const SimConfig& config, int trial) {
  const TrialPerturbation perturbation = DrawTrial(config, trial);
  return BuildTrial(genome, TrialConfig(config, perturbation), perturbation);
}

EvaluationResult EvaluateTrials(const Genome& genome, const SimConfig& config) {
  std::vector<EvaluationResult> trials;
  for (int k = 0; k < config.trials.count; ++k)
    trials.push_back(Evaluate(genome, config, k));
  return AggregateTrials(std::move(trials), config.trials);
}

EvaluationResult Evaluate(const Genome& genome, const SimConfig& nominal, int trial,
                          const StepObserver& observer) {
  const auto started = std::chrono::steady_clock::now();
  EvaluationResult result;
  if (std::string why = WhyNotEvaluable(genome, nominal, trial); !why.empty()) {
    result.status = EvalStatus::kInvalid;
    result.reason = std::move(why);
  } else {
    Episode episode(genome, nominal, trial);
    while (!episode.ended() && episode.Step()) {
      if (observer)
        observer(episode.steps() - 1, episode.world(), episode.task());
    }
    result = episode.Result();
  }
  result.wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace molecube::sim
