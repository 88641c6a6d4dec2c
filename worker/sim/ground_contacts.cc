#include "worker/sim/ground_contacts.h"

#include <algorithm>

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>

namespace molecube::sim {

namespace {

// A manifold's capacity (MANIFOLD_CACHE_SIZE in Bullet).
constexpr int kPointsPerManifold = 4;

}  // namespace

GroundContacts::GroundContacts(const CreatureLayout& layout, const std::vector<PartShape>& shapes,
                               const std::vector<const btCollisionObject*>& bodies,
                               const btCollisionObject* ground, btCollisionDispatcher* dispatcher,
                               double contact_threshold, double friction)
    : groups_(bodies.size()),
      ground_(ground),
      dispatcher_(dispatcher),
      margin_(0),
      threshold_(static_cast<btScalar>(contact_threshold)),
      friction_(static_cast<btScalar>(friction)) {
  for (size_t g = 0; g < groups_.size(); ++g)
    groups_[g].body = bodies[g];
  for (size_t p = 0; p < shapes.size(); ++p) {
    Group& group = groups_[layout.parts[p].group];
    const btConvexHullShape& hull = *shapes[p].shape;
    margin_ = hull.getMargin();  // the same for every part (group_bodies.h)
    // A part's vertices are far apart (a half edge at least), so Bullet
    // matches each new point with its own vertex's point of the last step.
    for (int i = 0; i < hull.getNumPoints(); ++i) {
      if (i % kPointsPerManifold == 0) {
        VertexSet set;
        set.manifold = dispatcher_->getNewManifold(group.body, ground_);
        set.manifold->setContactBreakingThreshold(threshold_);
        group.sets.push_back(std::move(set));
      }
      const btVector3 v = shapes[p].child * hull.getUnscaledPoints()[i];
      group.sets.back().vertices.push_back(v);
      group.reach = std::max(group.reach, v.length());
    }
  }
  for (Group& group : groups_)
    group.reach += margin_;
}

GroundContacts::~GroundContacts() {
  for (Group& group : groups_)
    for (VertexSet& set : group.sets)
      dispatcher_->releaseManifold(set.manifold);
}

void GroundContacts::Update() {
  const btTransform& ground_pose = ground_->getWorldTransform();
  const btVector3 up(0, 0, 1);
  for (Group& group : groups_) {
    const btTransform& pose = group.body->getWorldTransform();
    const btScalar height = pose.getOrigin().z();
    if (height - group.reach > threshold_) {
      for (VertexSet& set : group.sets)
        if (set.manifold->getNumContacts() > 0)
          set.manifold->clearManifold();
      continue;
    }
    // Only the height of each vertex decides; the rest of the point is
    // computed for the vertices that touch.
    const btVector3 z_row = pose.getBasis().getRow(2);
    btCollisionObjectWrapper wrap_body(nullptr, nullptr, group.body, pose, -1, -1);
    btCollisionObjectWrapper wrap_ground(nullptr, nullptr, ground_, ground_pose, -1, -1);
    for (VertexSet& set : group.sets) {
      btPersistentManifold& manifold = *set.manifold;
      btManifoldResult result(&wrap_body, &wrap_ground);
      result.setPersistentManifold(&manifold);
      for (const btVector3& v : set.vertices) {
        const btScalar distance = z_row.dot(v) + height - margin_;
        if (distance >= threshold_)
          continue;
        const btVector3 world = pose * v;
        result.addContactPoint(up, btVector3(world.x(), world.y(), 0), distance);
      }
      if (manifold.getNumContacts() == 0)
        continue;
      result.refreshContactPoints();
      for (int i = 0; i < manifold.getNumContacts(); ++i) {
        manifold.getContactPoint(i).m_combinedFriction = friction_;
      }
    }
  }
}

}  // namespace molecube::sim
