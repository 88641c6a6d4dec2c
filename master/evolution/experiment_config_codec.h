// ExperimentConfig to and from its protobuf message (run.db keeps the config
// as its text format). Apart from experiment_config.h, so that what uses
// the config does not include protobuf.
#pragma once

#include "master/evolution/experiment_config.h"
#include "molecube/v1/experiment.pb.h"

namespace molecube {

v1::ExperimentConfig ExperimentConfigToProto(const ExperimentConfig& config);
// Unset fields take the schema's defaults. No checks: see ExperimentConfigError.
ExperimentConfig ExperimentConfigFromProto(const v1::ExperimentConfig& proto);

}  // namespace molecube
