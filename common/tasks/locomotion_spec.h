// LOCOMOTION's settings: none (the paper's task, eq. 2; worker/sim/tasks/
// locomotion_task.h scores it).
#pragma once

namespace molecube {

struct LocomotionSpec {
  static constexpr const char* kKind = "LOCOMOTION";
  friend bool operator==(const LocomotionSpec&, const LocomotionSpec&) = default;
};

}  // namespace molecube
