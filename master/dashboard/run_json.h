// The dashboard's JSON views of one run dir, read from its run.db
// (read-only; a live run's master writes it meanwhile, WAL mode) and, for the
// master's own run, its LiveSnapshot. The numbers are the stored ones, as
// doubles that round-trip: the API returns exactly what run.db holds.
// Each call opens the store: the HTTP threads share nothing.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "master/dashboard/live_status.h"

namespace molecube {

// experiment, run_id, algorithm, seed, population, generations_planned,
// generation (completed generations), evaluations, best_fitness (null
// before the first generation), workers, state; with `live` also
// in_progress {generation, done, total}, evaluations_per_second,
// eta_seconds. Throws StoreError for a run dir without a readable run.db.
nlohmann::json RunStatusJson(const std::string& run_dir, const LiveSnapshot* live);
// One object per completed generation: generation, best, mean, median,
// worst, best_modules, ok, unstable, invalid, simulations, requeued,
// workers, wall_seconds, kept_spread, digest, completed_at.
nlohmann::json GenerationsJson(const std::string& run_dir);
// Over all generations, one object per operator: operator, applied,
// fallbacks, kept (the kept-set rule of report's table).
nlohmann::json OperatorsJson(const std::string& run_dir);
// {"text": the stored experiment config, protobuf text format}.
nlohmann::json ConfigJson(const std::string& run_dir);
// The worker table (WorkerRow) as JSON objects.
nlohmann::json WorkersJson(const std::vector<WorkerRow>& rows);
// A live campaign's figures (LiveSnapshot's campaign reading): state,
// runs_done, runs_running, runs_total, simulations_per_second, eta_seconds
// (null while not known), workers.
nlohmann::json CampaignJson(const LiveSnapshot& campaign);

}  // namespace molecube
