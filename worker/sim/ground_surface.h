// The static ground a task lays under the creature (worker/sim/task.h):
// its height and upward normal at every point. Without one the ground is
// the plane z = 0, which ground_contacts.h treats on its own, faster path.
// Immutable, so one surface serves the world and the viewer alike.
#pragma once

#include <Eigen/Core>

namespace molecube::sim {

class GroundSurface {
 public:
  virtual ~GroundSurface() = default;
  // Height (m) of the ground at (x, y) (world, m).
  virtual double Height(double x, double y) const = 0;
  // The upward unit normal there.
  virtual Eigen::Vector3d Normal(double x, double y) const = 0;
  // No point of the ground is higher than this (m).
  virtual double MaxHeight() const = 0;
};

}  // namespace molecube::sim
