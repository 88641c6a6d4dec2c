// ARTICULATED's settings: none yet (the solver's are SimConfig's
// solver_iterations and solver {}). Its world is
// worker/sim/representations/articulated_world.cc.
#pragma once

namespace molecube {

struct ArticulatedSpec {
  static constexpr const char* kKind = "ARTICULATED";
  friend bool operator==(const ArticulatedSpec&, const ArticulatedSpec&) = default;
};

}  // namespace molecube
