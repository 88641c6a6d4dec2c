// Collisions between the parts of one creature, done here instead of by
// Bullet's compound-compound algorithm, which measured 3-4x the cost of the
// rest of a step (docs/simulation.md). Every pair of parts in different
// rigid groups whose modules are not directly joined is a candidate. Each
// candidate keeps a proven lower bound on its distance (its gap), shrunk
// every step by how far the two parts can have moved; while it stays above
// the contact threshold the pair costs one subtraction. When it runs out,
// a bounding-sphere test, then the separating axis of the pair's last GJK,
// then GJK itself measure a new one. All three are exact: no contact is
// ever skipped. Parts that touch get a full manifold (face_contacts.h):
// every corner of the area where a face rests on a face. Contacts go into
// one persistent manifold per pair, which Bullet's solver then treats as
// its own; the friction coefficient in force is the config's.
// Owned by its world; Update runs on the world's thread, before each step.
#pragma once

#include <memory>
#include <vector>

#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <Eigen/Core>
#include <btBulletDynamicsCommon.h>

#include "worker/sim/creature_layout.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/hull_distance.h"

namespace molecube::sim {

struct CollisionPart {
  int body_index = 0;  // into SelfCollision's bodies: its group's rigid body or link collider
  const btConvexHullShape* shape = nullptr;
  btTransform child;    // part frame in the body frame
  btScalar radius = 0;  // bounding sphere about the part frame's origin, margin included
  btScalar reach = 0;   // farthest point from the body frame's origin, margin included
};

class SelfCollision {
 public:
  // shapes are indexed as layout.parts; body_of_group as layout groups.
  // creature_pairs: false makes no pair between a creature's own parts
  // (SimConfig::self_collision off), leaving those between a scene's
  // creatures (CreatureLayout::creatures) and those of AddObstacle.
  SelfCollision(const CreatureLayout& layout, const std::vector<PartShape>& shapes,
                const std::vector<const btCollisionObject*>& body_of_group,
                btCollisionDispatcher* dispatcher, double contact_threshold, double friction,
                bool creature_pairs = true);
  ~SelfCollision();
  SelfCollision(const SelfCollision&) = delete;
  SelfCollision& operator=(const SelfCollision&) = delete;

  // Another body of one convex hull (a task's box), a candidate with every
  // part of the creature, at `friction`. Its hull's polyhedral features
  // must be initialised; the body and the hull must outlive this.
  void AddObstacle(const btCollisionObject* body, const btConvexHullShape* hull, double friction);

  // Refreshes every candidate pair's contacts for the bodies' current poses.
  void Update();

 private:
  struct Pair {
    int a = 0, b = 0;
    btPersistentManifold* manifold = nullptr;
    btVector3 axis{0, 0, 0};  // separating direction of the last GJK; zero when none
    btScalar gap = 0;         // the parts are at least this far apart (m); 0 if unknown
    HullWarmStart warm;       // where the pair's next HullDistance starts
    btScalar friction = 0;    // the coefficient in force at its contacts
  };
  struct Body {
    const btCollisionObject* object = nullptr;
    btTransform last;                            // its pose at the previous Update
    btScalar moved_origin = 0, moved_basis = 0;  // |origin change|, Frobenius |basis change|
  };
  // A lower bound on the distance between the two parts along axis: the gap
  // between their support extents, margins included (negative if they overlap).
  btScalar GapAlong(const btVector3& axis, int a, int b) const;
  // Measures the pair anew: its gap, its contacts if they touch.
  void Measure(Pair& pair);
  // The GJK of hull_distance.h; false when the cores overlap.
  bool MeasureCores(Pair& pair, btManifoldResult* result);
  // Bullet's GJK with EPA, for cores that overlap.
  void MeasurePenetration(Pair& pair, btManifoldResult* result);
  // The part's hull vertices in world coordinates at this step.
  const Eigen::Vector3d* WorldVertices(int part);

  std::vector<CollisionPart> parts_;
  size_t creature_parts_ = 0;  // parts_[0, creature_parts_) are the creature's
  std::vector<Body> bodies_;
  std::vector<btTransform> world_;  // per part, this step
  std::vector<btScalar> moved_;     // per part: how far any of its points can have moved this step
  std::vector<std::vector<Eigen::Vector3d>> world_vertices_;  // per part, when computed this step
  std::vector<long> world_vertices_step_;                     // the step they are for
  long step_ = 0;
  std::vector<Pair> pairs_;
  btCollisionDispatcher* dispatcher_;
  btScalar threshold_;
  btScalar friction_;
  btVoronoiSimplexSolver simplex_;
  btGjkEpaPenetrationDepthSolver penetration_;
};

}  // namespace molecube::sim
