// RIGID_GROUPS' settings: none yet (the solver's are SimConfig's
// solver_iterations and solver {}). Its world is
// worker/sim/representations/rigid_group_world.cc.
#pragma once

namespace molecube {

struct RigidGroupsSpec {
  static constexpr const char* kKind = "RIGID_GROUPS";
  friend bool operator==(const RigidGroupsSpec&, const RigidGroupsSpec&) = default;
};

}  // namespace molecube
