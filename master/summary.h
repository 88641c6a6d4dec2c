// RUN_DIR/summary.json: what a run did, for people and scripts (docs/model.md
// "Contracts" lists the keys that must be there), and RUN_DIR/best.json,
// the best creature as a genome file molecube-sim and the viewer read.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "master/dispatch/worker_pool.h"
#include "master/evolution/evolution.h"
#include "master/evolution/experiment_config.h"
#include "master/store/run_store.h"

namespace molecube {

// Run totals come from `history` (every generation, across resumes); the
// fault counters from `session` (this master process).
// `other_physics`: workers admitted with other physics (run.db), which
// make the run not reproducible.
nlohmann::json SummaryJson(const ExperimentConfig& config, const EvolutionOutcome& outcome,
                           const std::vector<GenerationRecord>& history,
                           const DispatchTotals& session, double session_seconds,
                           const std::vector<std::string>& other_physics = {});

// Writes summary.json and best.json into run_dir; returns the summary.
nlohmann::json WriteSummary(const std::string& run_dir, const ExperimentConfig& config,
                            const EvolutionOutcome& outcome,
                            const std::vector<GenerationRecord>& history,
                            const DispatchTotals& session, double session_seconds,
                            const std::vector<std::string>& other_physics = {});

// Writes via a temporary file and a rename, so a reader never sees half a file.
void WriteJsonFile(const std::string& path, const nlohmann::json& json);

}  // namespace molecube
