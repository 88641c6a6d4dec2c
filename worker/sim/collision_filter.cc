#include "worker/sim/collision_filter.h"

#include <btBulletDynamicsCommon.h>

#include <BulletCollision/CollisionDispatch/btCompoundCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCompoundCompoundCollisionAlgorithm.h>
#include <mutex>

namespace molecube::sim {

CollisionFilter::CollisionFilter(std::vector<std::vector<bool>> joined, bool self_collision)
    : joined_(std::move(joined)), self_collision_(self_collision) {}

void CollisionFilter::Tag(btCollisionShape* shape, int module) const {
  shape->setUserPointer(const_cast<CollisionFilter*>(this));
  shape->setUserIndex(module);
}

namespace {

// Untagged shapes (the ground) collide with everything.
bool ChildPairMayCollide(const btCollisionShape* a, const btCollisionShape* b) {
  const auto* filter = static_cast<const CollisionFilter*>(a->getUserPointer());
  if (filter == nullptr || filter != b->getUserPointer()) return true;
  return filter->MayCollide(a->getUserIndex(), b->getUserIndex());
}

}  // namespace

void InstallCollisionCallbacks() {
  static std::once_flag installed;
  std::call_once(installed, [] {
    gCompoundChildShapePairCallback = &ChildPairMayCollide;
    gCompoundCompoundChildShapePairCallback = &ChildPairMayCollide;
  });
}

}  // namespace molecube::sim
