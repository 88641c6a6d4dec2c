// RUN_DIR/summary.json: what a run did, for people and scripts (DESIGN.md
// "Contracts" lists the keys that must be there).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "master/dispatch/dispatcher.h"
#include "master/evolution/evolution.h"
#include "master/evolution/experiment_config.h"

namespace molecube {

nlohmann::json SummaryJson(const ExperimentConfig& config, const EvolutionOutcome& outcome,
                           const DispatchTotals& totals, double wall_seconds);

// Writes via a temporary file and a rename, so a reader never sees half a file.
void WriteJsonFile(const std::string& path, const nlohmann::json& json);

}  // namespace molecube
