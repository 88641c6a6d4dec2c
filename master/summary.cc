#include "master/summary.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "common/build_info.h"
#include "common/genome_file.h"

namespace molecube {

nlohmann::json SummaryJson(const ExperimentConfig& config, const EvolutionOutcome& outcome,
                           const DispatchTotals& totals, double wall_seconds) {
  const Individual& best = outcome.final_ranked.individuals.front();
  const int generations = outcome.final_ranked.generation + 1;
  return {
      {"experiment", config.name},
      {"seed", config.seed},
      {"build_id", kBuildId},
      {"generations", generations},
      {"population_size", config.population_size},
      // Every individual of every generation got a fitness; the kept ones
      // reused theirs instead of being simulated again.
      {"evaluations", static_cast<int64_t>(generations) * config.population_size},
      {"simulations", totals.simulations},
      {"deduplicated", totals.deduplicated},
      {"best_fitness", best.result->fitness},
      {"best_status", StatusName(best.result->status)},
      {"best_id", best.id},
      {"best_modules", best.genome.modules.size()},
      {"best_genome", GenomeToJson(best.genome)},
      {"population_digest", PopulationDigest(outcome.final_ranked)},
      {"stop_reason", StopReasonName(outcome.reason)},
      {"wall_seconds", wall_seconds},
      {"requeued_tasks", totals.scheduler.requeued},
      {"speculative_attempts", totals.scheduler.speculative},
      {"dropped_late_results", totals.scheduler.duplicates},
      {"dropped_unknown_results", totals.scheduler.unknown},
      {"dropped_bad_messages", totals.transport.bad_messages},
      {"workers_lost", totals.scheduler.workers_lost},
      {"local_worker_restarts", totals.local_restarts},
  };
}

void WriteJsonFile(const std::string& path, const nlohmann::json& json) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << json.dump(2) << "\n";
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("{}: write failed: {}", temporary, std::strerror(errno)));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    throw std::runtime_error(fmt::format("{}: rename failed: {}", path, std::strerror(errno)));
  }
}

}  // namespace molecube
