// Genome files: protobuf text format (molecube.v1.Genome, .pbtxt) or JSON,
// {"body": "<packed hex>", "directives": [[[a, f, p], ...], ...]} with the
// integer steps of each module's sine terms. Throws InputError naming the
// file and what was wrong. Does not apply BodyLimits (validity.h does).
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "common/genome.h"

namespace molecube {

Genome ParseGenomeText(const std::string& text, const std::string& source, int gene_length);
Genome ParseGenomeJson(const std::string& text, const std::string& source, int gene_length);
// Picks the format by content: JSON when the first non-blank character is '{'.
Genome LoadGenomeFile(const std::string& path, int gene_length);

std::string GenomeToText(const Genome& genome);
nlohmann::json GenomeToJson(const Genome& genome);

}  // namespace molecube
