#include "worker/sim/self_collision.h"

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>

namespace molecube::sim {

SelfCollision::SelfCollision(const CreatureLayout& layout, const std::vector<PartShape>& shapes,
                             const std::vector<const btCollisionObject*>& body_of_group,
                             btCollisionDispatcher* dispatcher, double contact_threshold)
    : world_(shapes.size()),
      dispatcher_(dispatcher),
      threshold_(static_cast<btScalar>(contact_threshold)) {
  for (size_t p = 0; p < shapes.size(); ++p) {
    parts_.push_back({body_of_group[layout.parts[p].group], shapes[p].shape, shapes[p].child,
                      shapes[p].radius});
  }
  for (int a = 0; a < static_cast<int>(layout.parts.size()); ++a) {
    for (int b = a + 1; b < static_cast<int>(layout.parts.size()); ++b) {
      const Part& pa = layout.parts[a];
      const Part& pb = layout.parts[b];
      // Parts of one group never move relative to each other.
      if (pa.group == pb.group || layout.joined[pa.module][pb.module]) continue;
      Pair pair;
      pair.a = a;
      pair.b = b;
      pair.manifold = dispatcher_->getNewManifold(parts_[a].body, parts_[b].body);
      pair.manifold->setContactBreakingThreshold(threshold_);
      pairs_.push_back(pair);
    }
  }
}

SelfCollision::~SelfCollision() {
  for (Pair& pair : pairs_) dispatcher_->releaseManifold(pair.manifold);
}

bool SelfCollision::SeparatedAlong(const btVector3& axis, int a, int b) const {
  // Support extents of each hull along the axis, margins included.
  auto extent = [&](int part, btScalar* low, btScalar* high) {
    const btTransform& t = world_[part];
    const btVector3 local = axis * t.getBasis();  // R^T axis
    const btScalar offset = axis.dot(t.getOrigin());
    const btConvexHullShape& hull = *parts_[part].shape;
    btScalar lo = BT_LARGE_FLOAT, hi = -BT_LARGE_FLOAT;
    for (int i = 0; i < hull.getNumPoints(); ++i) {
      const btScalar d = local.dot(hull.getUnscaledPoints()[i]);
      lo = btMin(lo, d);
      hi = btMax(hi, d);
    }
    const btScalar margin = hull.getMargin();
    *low = lo + offset - margin;
    *high = hi + offset + margin;
  };
  btScalar lo_a, hi_a, lo_b, hi_b;
  extent(a, &lo_a, &hi_a);
  extent(b, &lo_b, &hi_b);
  return lo_b - hi_a > threshold_ || lo_a - hi_b > threshold_;
}

void SelfCollision::Update() {
  for (size_t p = 0; p < parts_.size(); ++p) {
    world_[p] = parts_[p].body->getWorldTransform() * parts_[p].child;
  }
  for (Pair& pair : pairs_) {
    const btTransform& ta = world_[pair.a];
    const btTransform& tb = world_[pair.b];
    const btScalar reach =
        static_cast<btScalar>(parts_[pair.a].radius + parts_[pair.b].radius) + threshold_;
    if ((ta.getOrigin() - tb.getOrigin()).length2() > reach * reach ||
        (!pair.axis.fuzzyZero() && SeparatedAlong(pair.axis, pair.a, pair.b))) {
      if (pair.manifold->getNumContacts() > 0) pair.manifold->clearManifold();
      continue;
    }
    const CollisionPart& a = parts_[pair.a];
    const CollisionPart& b = parts_[pair.b];
    btCollisionObjectWrapper wrap_a(nullptr, a.shape, a.body, ta, -1, pair.a);
    btCollisionObjectWrapper wrap_b(nullptr, b.shape, b.body, tb, -1, pair.b);
    btManifoldResult result(&wrap_a, &wrap_b);
    result.setPersistentManifold(pair.manifold);
    btGjkPairDetector gjk(a.shape, b.shape, &simplex_, &penetration_);
    // Start from last step's axis: the poses moved little, so GJK needs
    // fewer iterations from there than from its default guess.
    if (!pair.axis.fuzzyZero()) gjk.setCachedSeparatingAxis(pair.axis);
    btDiscreteCollisionDetectorInterface::ClosestPointInput input;
    input.m_transformA = ta;
    input.m_transformB = tb;
    gjk.getClosestPoints(input, result, nullptr);
    ++gjk_runs_;
    pair.axis = gjk.getCachedSeparatingAxis();
    if (!pair.axis.fuzzyZero()) pair.axis.normalize();
    result.refreshContactPoints();
  }
}

}  // namespace molecube::sim
