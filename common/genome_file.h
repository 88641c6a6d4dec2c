// Genome files: protobuf text format (molecube.v1.Genome, .pbtxt) or JSON,
// {"body": "<packed hex>", "directives": [[[a, f, p], ...], ...]} with the
// integer steps of each module's sine terms; or creature files
// (molecube.v1.Creature, text format): a genome with the simulation config
// it was evaluated with. Throws InputError naming the file and what was
// wrong. Does not apply BodyLimits (validity.h does).
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "common/evaluation.h"
#include "common/genome.h"
#include "common/sim_config.h"

namespace molecube {

Genome ParseGenomeText(const std::string& text, const std::string& source, int gene_length);
Genome ParseGenomeJson(const std::string& text, const std::string& source, int gene_length);
// Picks the format by content: JSON when the first non-blank character is '{'.
Genome LoadGenomeFile(const std::string& path, int gene_length);

// A genome, and the sim config when the file carries one.
struct CreatureFile {
  Genome genome;
  std::optional<SimConfig> sim_config;
  // The stored fitness and each trial's, when the file carries them.
  std::optional<double> fitness;
  std::vector<double> trial_fitness;
  int physics_version = 1;  // that of the stored fitness (common/physics_version.h)
};
// Any genome or creature file. The gene length is the carried config's
// max_modules, else `gene_length`.
CreatureFile LoadCreatureFile(const std::string& path, int gene_length);

std::string GenomeToText(const Genome& genome);
// A creature file's text (molecube.v1.Creature), with the stored result and
// the physics version it was computed under.
std::string CreatureToText(const Genome& genome, const SimConfig& config,
                           const EvaluationResult& stored, int physics_version);
// What a stored fitness that a replay did not meet may owe it to: another
// physics version, or else another build or machine.
std::string StoredFitnessMismatch(int physics_version);
nlohmann::json GenomeToJson(const Genome& genome);

}  // namespace molecube
