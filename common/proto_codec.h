// Conversions between the model's value types and the generated protobuf
// messages of molecube.v1. The only place of common/ that includes them.
// Pure functions; thread-safe.
#pragma once

#include "common/evaluation.h"
#include "common/genome.h"
#include "common/sim_config.h"
#include "common/validity.h"
#include "molecube/v1/evaluation.pb.h"
#include "molecube/v1/genome.pb.h"
#include "molecube/v1/sim_config.pb.h"

namespace molecube {

v1::Genome GenomeToProto(const Genome& genome);
// The same into *proto, cleared first. For the hot paths: a message reused
// keeps its sub-messages' memory, and one on an arena allocates from it.
void GenomeToProto(const Genome& genome, v1::Genome* proto);
// Decodes the body words (body_codec.h, DecodeBody) and attaches one
// directive per module; a directive count that differs from the module
// count fails with kDirectiveCountMismatch. Does not apply BodyLimits.
Validity GenomeFromProto(const v1::Genome& proto, int gene_length, Genome* genome);

v1::SimConfig SimConfigToProto(const SimConfig& config);
// Unset fields take the schema's defaults.
SimConfig SimConfigFromProto(const v1::SimConfig& proto);
// "" unless the message sets a retired field, else which and what replaces it.
std::string RetiredSimConfigFieldError(const v1::SimConfig& proto);
// "" unless a genome of partners does not decode, else which and why
// ("partners[1]: ..."). SimConfigFromProto keeps such a partner with no
// modules, which SimConfigError refuses less precisely.
std::string PartnerDecodeError(const v1::SimConfig& proto);

v1::EvaluationResult ResultToProto(const EvaluationResult& result);
EvaluationResult ResultFromProto(const v1::EvaluationResult& proto);

}  // namespace molecube
