// Which pairs of module parts may collide: everything except the parts of
// one module and those of a module and its parent (directly joined). Bullet
// asks through process-wide callbacks that see only the two child shapes,
// so each shape carries its module index (user index) and its world's
// filter (user pointer): the callbacks never touch global data, and any
// number of simulation threads may run at once. Immutable once built.
#pragma once

#include <vector>

class btCollisionShape;

namespace molecube::sim {

class CollisionFilter {
 public:
  // joined[a][b]: modules a and b never collide. self_collision false: no
  // two modules collide (the ground still does).
  CollisionFilter(std::vector<std::vector<bool>> joined, bool self_collision);

  bool MayCollide(int module_a, int module_b) const {
    return self_collision_ && !joined_[module_a][module_b];
  }
  // Tags a shape as a part of `module` under this filter.
  void Tag(btCollisionShape* shape, int module) const;

 private:
  std::vector<std::vector<bool>> joined_;
  bool self_collision_;
};

// Installs Bullet's compound child-pair callbacks (once per process;
// idempotent and thread-safe).
void InstallCollisionCallbacks();

}  // namespace molecube::sim
