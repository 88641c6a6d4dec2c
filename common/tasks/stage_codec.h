// The stages of a task's settings (common/stage_spec.h) from and to their
// schema field, for the kinds' codecs under common/tasks/.
#pragma once

#include <vector>

#include "common/stage_spec.h"
#include "molecube/v1/sim_config.pb.h"

namespace molecube {

inline std::vector<StageSpec> StagesFromProto(
    const google::protobuf::RepeatedPtrField<v1::StageSpec>& field) {
  std::vector<StageSpec> stages;
  for (const v1::StageSpec& m : field)
    stages.push_back({m.kind(), m.weight(), m.goal_modules()});
  return stages;
}

inline void StagesToProto(const std::vector<StageSpec>& stages,
                          google::protobuf::RepeatedPtrField<v1::StageSpec>* field) {
  for (const StageSpec& stage : stages) {
    v1::StageSpec* m = field->Add();
    m->set_kind(stage.kind);
    m->set_weight(stage.weight);
    m->set_goal_modules(stage.goal_modules);
  }
}

}  // namespace molecube
