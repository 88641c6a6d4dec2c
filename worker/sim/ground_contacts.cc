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
                               const btCollisionObject* ground, const GroundSurface* surface,
                               btCollisionDispatcher* dispatcher, double contact_threshold,
                               double friction)
    : groups_(bodies.size()),
      ground_(ground),
      surface_(surface),
      dispatcher_(dispatcher),
      margin_(0),
      threshold_(static_cast<btScalar>(contact_threshold)),
      friction_(static_cast<btScalar>(friction)) {
  for (size_t g = 0; g < groups_.size(); ++g) {
    groups_[g].body = bodies[g];
    groups_[g].friction = friction_;
  }
  for (size_t p = 0; p < shapes.size(); ++p) {
    Group& group = groups_[layout.parts[p].group];
    const btConvexHullShape& hull = *shapes[p].shape;
    margin_ = hull.getMargin();  // the same for every part (group_bodies.h)
    for (int i = 0; i < hull.getNumPoints(); ++i)
      AddVertex(group, shapes[p].child * hull.getUnscaledPoints()[i], i);
  }
  for (Group& group : groups_)
    group.reach += margin_;
}

void GroundContacts::AddVertex(Group& group, const btVector3& v, int index) {
  // A part's vertices are far apart (a half edge at least), so Bullet
  // matches each new point with its own vertex's point of the last step.
  if (index % kPointsPerManifold == 0) {
    VertexSet set;
    set.manifold = dispatcher_->getNewManifold(group.body, ground_);
    set.manifold->setContactBreakingThreshold(threshold_);
    group.sets.push_back(std::move(set));
  }
  group.sets.back().vertices.push_back(v);
  group.reach = std::max(group.reach, v.length());
}

void GroundContacts::AddBody(const btCollisionObject* body, const std::vector<btVector3>& vertices,
                             double friction) {
  Group& group = groups_.emplace_back();
  group.body = body;
  group.friction = static_cast<btScalar>(friction);
  for (size_t i = 0; i < vertices.size(); ++i)
    AddVertex(group, vertices[i], static_cast<int>(i));
  group.reach += margin_;
}

void GroundContacts::UpdateOnSurface(Group& group) {
  const btTransform& pose = group.body->getWorldTransform();
  if (pose.getOrigin().z() - group.reach - surface_->MaxHeight() > threshold_) {
    for (VertexSet& set : group.sets)
      if (set.manifold->getNumContacts() > 0)
        set.manifold->clearManifold();
    return;
  }
  btCollisionObjectWrapper wrap_body(nullptr, nullptr, group.body, pose, -1, -1);
  btCollisionObjectWrapper wrap_ground(nullptr, nullptr, ground_, ground_->getWorldTransform(), -1,
                                       -1);
  for (VertexSet& set : group.sets) {
    btPersistentManifold& manifold = *set.manifold;
    btManifoldResult result(&wrap_body, &wrap_ground);
    result.setPersistentManifold(&manifold);
    for (const btVector3& v : set.vertices) {
      const btVector3 world = pose * v;
      const double height = surface_->Height(world.x(), world.y());
      const Eigen::Vector3d n = surface_->Normal(world.x(), world.y());
      // The vertex's distance from the tangent plane at the point below it.
      const btScalar gap = static_cast<btScalar>((world.z() - height) * n.z());
      const btScalar distance = gap - margin_;
      if (distance >= threshold_)
        continue;
      const btVector3 normal(static_cast<btScalar>(n.x()), static_cast<btScalar>(n.y()),
                             static_cast<btScalar>(n.z()));
      result.addContactPoint(normal, world - normal * gap, distance);
    }
    if (manifold.getNumContacts() == 0)
      continue;
    result.refreshContactPoints();
    for (int i = 0; i < manifold.getNumContacts(); ++i)
      manifold.getContactPoint(i).m_combinedFriction = group.friction;
  }
}

GroundContacts::~GroundContacts() {
  for (Group& group : groups_)
    for (VertexSet& set : group.sets)
      dispatcher_->releaseManifold(set.manifold);
}

std::vector<int> GroundContacts::PointsByGroup(int groups) const {
  std::vector<int> points(static_cast<size_t>(groups), 0);
  for (int g = 0; g < groups && g < static_cast<int>(groups_.size()); ++g) {
    for (const VertexSet& set : groups_[static_cast<size_t>(g)].sets)
      points[static_cast<size_t>(g)] += set.manifold->getNumContacts();
  }
  return points;
}

void GroundContacts::Update() {
  const btTransform& ground_pose = ground_->getWorldTransform();
  const btVector3 up(0, 0, 1);
  for (Group& group : groups_) {
    if (surface_ != nullptr) {
      UpdateOnSurface(group);
      continue;
    }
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
        manifold.getContactPoint(i).m_combinedFriction = group.friction;
      }
    }
  }
}

}  // namespace molecube::sim
