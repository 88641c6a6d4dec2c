// Collisions between the parts of one creature, done here instead of by
// Bullet's compound-compound algorithm, which measured 3-4x the cost of the
// rest of a step (docs/simulation.md). Every pair of parts in different
// rigid groups whose modules are not directly joined is a candidate; each
// step, a candidate is dropped by a bounding-sphere test or by the
// separating axis it had last step (both exact: they prove separation), and
// only the rest run GJK. Contacts go into one persistent manifold per pair,
// which Bullet's solver then treats as its own.
// Owned by its world; Update runs on the world's thread, before each step.
#pragma once

#include <memory>
#include <vector>

#include <btBulletDynamicsCommon.h>

#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include "worker/sim/creature_layout.h"
#include "worker/sim/group_bodies.h"

namespace molecube::sim {

struct CollisionPart {
  const btCollisionObject* body = nullptr;  // the group's rigid body or link collider
  const btConvexHullShape* shape = nullptr;
  btTransform child;  // part frame in the body frame
  double radius = 0;  // bounding sphere about the part frame's origin, margin included
};

class SelfCollision {
 public:
  // shapes are indexed as layout.parts; body_of_group as layout groups.
  SelfCollision(const CreatureLayout& layout, const std::vector<PartShape>& shapes,
                const std::vector<const btCollisionObject*>& body_of_group,
                btCollisionDispatcher* dispatcher, double contact_threshold);
  ~SelfCollision();
  SelfCollision(const SelfCollision&) = delete;
  SelfCollision& operator=(const SelfCollision&) = delete;

  // Refreshes every candidate pair's contacts for the bodies' current poses.
  void Update();

  int candidate_pairs() const { return static_cast<int>(pairs_.size()); }
  // GJK runs since construction (for the benchmark and the docs).
  long gjk_runs() const { return gjk_runs_; }

 private:
  struct Pair {
    int a = 0, b = 0;
    btPersistentManifold* manifold = nullptr;
    btVector3 axis{0, 0, 0};  // last separating direction; zero when none
  };
  // True when the two parts, projected on axis, are farther apart than the
  // contact threshold.
  bool SeparatedAlong(const btVector3& axis, int a, int b) const;

  std::vector<CollisionPart> parts_;
  std::vector<btTransform> world_;  // per part, this step
  std::vector<Pair> pairs_;
  btCollisionDispatcher* dispatcher_;
  btScalar threshold_;
  btVoronoiSimplexSolver simplex_;
  btGjkEpaPenetrationDepthSolver penetration_;
  long gjk_runs_ = 0;
};

}  // namespace molecube::sim
