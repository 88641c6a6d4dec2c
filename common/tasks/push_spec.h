// PUSH's settings: the C++ mirror of molecube.v1.PushSpec, whose comments
// give each field's unit and range (the defaults here equal the schema's).
// The task itself is worker/sim/tasks/push_task.h.
#pragma once

#include <vector>

#include "common/stage_spec.h"

namespace molecube {

struct PushSpec {
  static constexpr const char* kKind = "PUSH";
  double box_width_modules = 2.0;
  double box_depth_modules = 1.0;
  double box_height_modules = 1.0;
  double box_mass_kg = 0.5;
  double box_friction = 0.8;
  double gap_modules = 0.5;
  // Stages of kReachBox and kPushBox (docs/tasks.md); none: the box's eq. 2.
  std::vector<StageSpec> stages;
  friend bool operator==(const PushSpec&, const PushSpec&) = default;
};

// PUSH's stage kinds: the nearest corner of the creature's parts to the
// box, then the box pushed (paper eq. 2 on it).
inline constexpr const char* kReachBox = "REACH_BOX";
inline constexpr const char* kPushBox = "PUSH_BOX";

}  // namespace molecube
