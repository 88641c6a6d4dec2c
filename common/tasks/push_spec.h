// PUSH's settings: the C++ mirror of molecube.v1.PushSpec, whose comments
// give each field's unit and range (the defaults here equal the schema's).
// The task itself is worker/sim/tasks/push_task.h.
#pragma once

namespace molecube {

struct PushSpec {
  static constexpr const char* kKind = "PUSH";
  double box_width_modules = 2.0;
  double box_depth_modules = 1.0;
  double box_height_modules = 1.0;
  double box_mass_kg = 0.5;
  double box_friction = 0.8;
  double gap_modules = 0.5;
  friend bool operator==(const PushSpec&, const PushSpec&) = default;
};

}  // namespace molecube
