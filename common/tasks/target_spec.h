// TARGET's settings: the C++ mirror of molecube.v1.TargetSpec, whose
// comments give each field's unit and range (the defaults here equal the
// schema's). The task itself is worker/sim/tasks/target_task.h.
#pragma once

#include <vector>

#include "common/stage_spec.h"

namespace molecube {

struct TargetSpec {
  static constexpr const char* kKind = "TARGET";
  double distance_modules = 5.0;
  std::vector<double> bearings_deg;  // empty: kDefaultBearingsDeg
  // Stages of kReachTarget (docs/tasks.md); none: the distance closed.
  std::vector<StageSpec> stages;
  // The bearing of trial `trial` (degrees from +y towards +x).
  double BearingDeg(int trial) const;
  friend bool operator==(const TargetSpec&, const TargetSpec&) = default;
};
inline constexpr double kDefaultBearingsDeg[] = {-60.0, 60.0};
// TARGET's stage kind: the distance to the target closed.
inline constexpr const char* kReachTarget = "REACH_TARGET";

}  // namespace molecube
