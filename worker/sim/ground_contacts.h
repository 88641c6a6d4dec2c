// Contacts between a creature and the ground, made here instead
// of by Bullet's collision pipeline. Every part is a convex hull rounded by
// its collision margin, so its distance to the plane is exactly that of its
// lowest hull vertex less the margin: a dot product per vertex, where
// Bullet's compound and convex-plane algorithms cost several times more
// (docs/simulation.md). On a task's terrain (ground_surface.h) a vertex's
// distance is measured along the surface's normal below it, the terrain
// being locally its tangent plane. Every vertex closer than the contact
// threshold is a contact point, so a face lying flat touches at all its
// corners at once.
// One persistent manifold per rigid group: Bullet keeps its 4 widest points
// with the deepest, which is what the solver needs to hold a rigid body up.
// Owned by its world; Update runs on the world's thread, before each step.
#pragma once

#include <vector>

#include <btBulletDynamicsCommon.h>

#include "worker/sim/creature_layout.h"
#include "worker/sim/ground_surface.h"
#include "worker/sim/group_bodies.h"

namespace molecube::sim {

class GroundContacts {
 public:
  // shapes are indexed as layout.parts; bodies as layout groups. ground is
  // the static body the contacts push against; surface its shape, or
  // nullptr for the plane z = 0 (it must outlive this). `friction` is the
  // coefficient in force at the creature's contacts.
  GroundContacts(const CreatureLayout& layout, const std::vector<PartShape>& shapes,
                 const std::vector<const btCollisionObject*>& bodies,
                 const btCollisionObject* ground, const GroundSurface* surface,
                 btCollisionDispatcher* dispatcher, double contact_threshold, double friction);
  ~GroundContacts();
  GroundContacts(const GroundContacts&) = delete;
  GroundContacts& operator=(const GroundContacts&) = delete;

  // Another body on the ground (a task's box): its hull's vertices in its
  // frame, rounded by the same margin as the creature's parts, with the
  // coefficient in force at its contacts.
  void AddBody(const btCollisionObject* body, const std::vector<btVector3>& vertices,
               double friction);

  // Refreshes every group's ground contacts for the bodies' current poses.
  void Update();
  // The contact points of the first `groups` groups (the creature's, in
  // layout order) as the last Update made them.
  std::vector<int> PointsByGroup(int groups) const;

 private:
  // Up to 4 vertices of one part, in the body frame, and their manifold.
  struct VertexSet {
    btPersistentManifold* manifold = nullptr;
    std::vector<btVector3> vertices;
  };
  struct Group {
    const btCollisionObject* body = nullptr;
    std::vector<VertexSet> sets;
    btScalar reach = 0;  // largest distance of a vertex from the body origin, margin included
    btScalar friction = 0;
  };
  // Adds vertex v (body frame) to the group, in sets of a manifold's size.
  void AddVertex(Group& group, const btVector3& v, int index);
  // The contacts of one group on the terrain.
  void UpdateOnSurface(Group& group);

  std::vector<Group> groups_;
  const btCollisionObject* ground_;
  const GroundSurface* surface_;
  btCollisionDispatcher* dispatcher_;
  btScalar margin_;
  btScalar threshold_;
  btScalar friction_;
};

}  // namespace molecube::sim
