// DISTANCE's settings: the C++ mirror of molecube.v1.DistanceSpec (the
// defaults here equal the schema's). The task is
// worker/sim/tasks/distance_task.cc; being the smallest task with settings,
// it is the template for a new one (docs/tasks.md, "The seam").
#pragma once

namespace molecube {

struct DistanceSpec {
  static constexpr const char* kKind = "DISTANCE";
  double height_weight = 0.0;
  friend bool operator==(const DistanceSpec&, const DistanceSpec&) = default;
};

}  // namespace molecube
