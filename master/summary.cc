#include "master/summary.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

#include "common/build_info.h"
#include "common/genome_file.h"
#include "common/physics_version.h"

namespace molecube {

nlohmann::json SummaryJson(const ExperimentConfig& config, const EvolutionOutcome& outcome,
                           const std::vector<GenerationRecord>& history,
                           const DispatchTotals& session, double session_seconds,
                           const std::vector<std::string>& other_physics) {
  const Individual& best = outcome.final_ranked.individuals.front();
  const int generations = outcome.final_ranked.generation + 1;
  int64_t simulations = 0, requeued = 0;
  double wall = 0;
  for (const GenerationRecord& r : history) {
    simulations += r.simulations;
    requeued += r.requeued;
    wall += r.wall_seconds;
  }
  nlohmann::json summary = {
      {"experiment", config.name},
      {"seed", config.seed},
      {"build_id", kBuildId},
      {"physics_version", kPhysicsVersion},
      {"generations", generations},
      {"population_size", config.population_size},
      // Every individual of every generation got a fitness; the kept ones
      // reused theirs instead of being simulated again.
      {"evaluations", static_cast<int64_t>(generations) * config.population_size},
      {"simulations", simulations},
      {"best_fitness", best.result->fitness},
      {"best_status", StatusName(best.result->status)},
      {"best_id", best.id},
      {"best_modules", best.genome.modules.size()},
      {"best_genome", GenomeToJson(best.genome)},
      {"population_digest", PopulationDigest(outcome.final_ranked)},
      {"stop_reason", StopReasonName(outcome.reason)},
      {"algorithm", config.algorithm.kind()},
      // The generations' wall time, summed over every session of the run.
      {"wall_seconds", wall},
      {"requeued_tasks", requeued},
      // Every worker simulated the run's physics bit for bit, unless some
      // were admitted with other physics (--accept-any-physics).
      {"reproducible", other_physics.empty()},
      {"other_physics_workers", other_physics},
      {"session",
       {{"wall_seconds", session_seconds},
        {"simulations", session.simulations},
        {"deduplicated", session.deduplicated},
        {"requeued_tasks", session.scheduler.requeued},
        {"speculative_attempts", session.scheduler.speculative},
        {"dropped_late_results", session.scheduler.duplicates},
        {"dropped_unknown_results", session.scheduler.unknown},
        {"dropped_bad_messages", session.transport.bad_messages},
        {"workers_lost", session.scheduler.workers_lost},
        {"local_worker_restarts", session.local_restarts},
        {"verifications", session.verifications},
        {"reused_saved_results", session.reused},
        {"suspect_workers", session.suspects},
        {"calibration_simulations", session.calibrations},
        {"other_physics_refused", session.other_physics_refused},
        {"other_physics_admitted", session.other_physics_admitted}}},
  };
  if (outcome.archive) {
    // MAP-Elites: the archive (docs/quality-diversity.md); best_* and
    // population_digest are of its elites, ranked.
    summary["archive_cells"] = outcome.archive->cells;
    summary["archive_occupied"] = outcome.archive->occupied;
    summary["archive_coverage"] = outcome.archive->coverage;
    summary["qd_score"] = outcome.archive->qd_score;
    summary["qd_offset"] = outcome.archive->qd_offset;
    summary["archive_digest"] = outcome.archive->digest;
  }
  return summary;
}

nlohmann::json WriteSummary(const std::string& run_dir, const ExperimentConfig& config,
                            const EvolutionOutcome& outcome,
                            const std::vector<GenerationRecord>& history,
                            const DispatchTotals& session, double session_seconds,
                            const std::vector<std::string>& other_physics) {
  const nlohmann::json summary =
      SummaryJson(config, outcome, history, session, session_seconds, other_physics);
  const std::filesystem::path dir(run_dir);
  WriteJsonFile((dir / "summary.json").string(), summary);
  WriteJsonFile((dir / "best.json").string(), summary["best_genome"]);
  return summary;
}

void WriteJsonFile(const std::string& path, const nlohmann::json& json) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << json.dump(2) << "\n";
    out.flush();
    if (!out)
      throw std::runtime_error(
          fmt::format("{}: write failed: {}", temporary, std::generic_category().message(errno)));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    throw std::runtime_error(
        fmt::format("{}: rename failed: {}", path, std::generic_category().message(errno)));
  }
}

}  // namespace molecube
