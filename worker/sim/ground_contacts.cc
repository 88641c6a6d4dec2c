#include "worker/sim/ground_contacts.h"

#include <algorithm>

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>

namespace molecube::sim {

GroundContacts::GroundContacts(const CreatureLayout& layout, const std::vector<PartShape>& shapes,
                               const std::vector<const btCollisionObject*>& bodies,
                               const btCollisionObject* ground, btCollisionDispatcher* dispatcher,
                               double contact_threshold)
    : groups_(bodies.size()),
      ground_(ground),
      dispatcher_(dispatcher),
      margin_(0),
      threshold_(static_cast<btScalar>(contact_threshold)) {
  for (size_t p = 0; p < shapes.size(); ++p) {
    Group& group = groups_[layout.parts[p].group];
    const btConvexHullShape& hull = *shapes[p].shape;
    margin_ = hull.getMargin();  // the same for every part (group_bodies.h)
    for (int i = 0; i < hull.getNumPoints(); ++i) {
      const btVector3 v = shapes[p].child * hull.getUnscaledPoints()[i];
      group.vertices.push_back(v);
      group.reach = std::max(group.reach, v.length());
    }
  }
  for (size_t g = 0; g < groups_.size(); ++g) {
    groups_[g].body = bodies[g];
    groups_[g].reach += margin_;
    groups_[g].manifold = dispatcher_->getNewManifold(bodies[g], ground_);
    groups_[g].manifold->setContactBreakingThreshold(threshold_);
  }
}

GroundContacts::~GroundContacts() {
  for (Group& group : groups_) dispatcher_->releaseManifold(group.manifold);
}

void GroundContacts::Update() {
  const btTransform& ground_pose = ground_->getWorldTransform();
  const btVector3 up(0, 0, 1);
  for (Group& group : groups_) {
    const btTransform& pose = group.body->getWorldTransform();
    const btScalar height = pose.getOrigin().z();
    if (height - group.reach > threshold_) {
      if (group.manifold->getNumContacts() > 0) group.manifold->clearManifold();
      continue;
    }
    // Only the height of each vertex decides; the rest of the point is
    // computed for the vertices that touch.
    const btVector3 z_row = pose.getBasis().getRow(2);
    btCollisionObjectWrapper wrap_body(nullptr, nullptr, group.body, pose, -1, -1);
    btCollisionObjectWrapper wrap_ground(nullptr, nullptr, ground_, ground_pose, -1, -1);
    btManifoldResult result(&wrap_body, &wrap_ground);
    result.setPersistentManifold(group.manifold);
    for (const btVector3& v : group.vertices) {
      const btScalar distance = z_row.dot(v) + height - margin_;
      if (distance >= threshold_) continue;
      const btVector3 world = pose * v;
      result.addContactPoint(up, btVector3(world.x(), world.y(), 0), distance);
    }
    if (group.manifold->getNumContacts() > 0) result.refreshContactPoints();
  }
}

}  // namespace molecube::sim
