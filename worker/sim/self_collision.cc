#include "worker/sim/self_collision.h"

#include <algorithm>

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>

#include "worker/sim/face_contacts.h"

namespace molecube::sim {

SelfCollision::SelfCollision(const CreatureLayout& layout, const std::vector<PartShape>& shapes,
                             const std::vector<const btCollisionObject*>& body_of_group,
                             btCollisionDispatcher* dispatcher, double contact_threshold,
                             double friction, bool creature_pairs)
    : world_(shapes.size()),
      dispatcher_(dispatcher),
      threshold_(static_cast<btScalar>(contact_threshold)),
      friction_(static_cast<btScalar>(friction)) {
  for (const btCollisionObject* body : body_of_group)
    bodies_.push_back({body, body->getWorldTransform()});
  for (size_t p = 0; p < shapes.size(); ++p) {
    const int group = layout.parts[p].group;
    const btConvexHullShape& hull = *shapes[p].shape;
    btScalar reach = 0;
    for (int i = 0; i < hull.getNumPoints(); ++i) {
      reach = btMax(reach, (shapes[p].child * hull.getUnscaledPoints()[i]).length());
    }
    parts_.push_back({group, shapes[p].shape, shapes[p].child,
                      static_cast<btScalar>(shapes[p].radius), reach + hull.getMargin()});
  }
  creature_parts_ = parts_.size();
  moved_.resize(parts_.size());
  world_vertices_.resize(parts_.size());
  world_vertices_step_.assign(parts_.size(), -1);
  // A scene's creatures (scene_layout.h) always collide with each other.
  std::vector<int> creature_of_module(layout.parts_of_module.size(), 0);
  for (size_t c = 0; c < layout.creatures.size(); ++c) {
    const CreatureRange& range = layout.creatures[c];
    for (int m = 0; m < range.module_count; ++m)
      creature_of_module[static_cast<size_t>(range.first_module) + static_cast<size_t>(m)] =
          static_cast<int>(c);
  }
  for (int a = 0; a < static_cast<int>(layout.parts.size()); ++a) {
    for (int b = a + 1; b < static_cast<int>(layout.parts.size()); ++b) {
      const Part& pa = layout.parts[a];
      const Part& pb = layout.parts[b];
      // Parts of one group never move relative to each other.
      if (pa.group == pb.group || layout.joined[pa.module][pb.module])
        continue;
      if (!creature_pairs && creature_of_module[static_cast<size_t>(pa.module)] ==
                                 creature_of_module[static_cast<size_t>(pb.module)])
        continue;
      Pair pair;
      pair.a = a;
      pair.b = b;
      pair.manifold = dispatcher_->getNewManifold(body_of_group[pa.group], body_of_group[pb.group]);
      pair.manifold->setContactBreakingThreshold(threshold_);
      pair.friction = friction_;
      pairs_.push_back(pair);
    }
  }
}

void SelfCollision::AddObstacle(const btCollisionObject* body, const btConvexHullShape* hull,
                                double friction) {
  btScalar reach = 0;
  for (int i = 0; i < hull->getNumPoints(); ++i)
    reach = btMax(reach, hull->getUnscaledPoints()[i].length());
  reach += hull->getMargin();
  const int body_index = static_cast<int>(bodies_.size());
  bodies_.push_back({body, body->getWorldTransform()});
  btTransform identity;
  identity.setIdentity();
  const int obstacle = static_cast<int>(parts_.size());
  parts_.push_back({body_index, hull, identity, reach, reach});
  world_.emplace_back();
  moved_.push_back(0);
  world_vertices_.emplace_back();
  world_vertices_step_.push_back(-1);
  for (size_t p = 0; p < creature_parts_; ++p) {
    Pair pair;
    pair.a = static_cast<int>(p);
    pair.b = obstacle;
    pair.manifold = dispatcher_->getNewManifold(bodies_[parts_[p].body_index].object,
                                                bodies_[body_index].object);
    pair.manifold->setContactBreakingThreshold(threshold_);
    pair.friction = static_cast<btScalar>(friction);
    pairs_.push_back(pair);
  }
}

SelfCollision::~SelfCollision() {
  for (Pair& pair : pairs_)
    dispatcher_->releaseManifold(pair.manifold);
}

btScalar SelfCollision::GapAlong(const btVector3& axis, int a, int b) const {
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
  return btMax(lo_b - hi_a, lo_a - hi_b);
}

namespace {

// Float rounding in the motion bounds, per step (m): far below any contact
// threshold, far above the rounding.
constexpr btScalar kRoundingAllowance = 1e-6f;

btScalar FrobeniusDistance(const btMatrix3x3& a, const btMatrix3x3& b) {
  btScalar sum = 0;
  for (int r = 0; r < 3; ++r)
    sum += (a[r] - b[r]).length2();
  return btSqrt(sum);
}

}  // namespace

void SelfCollision::Measure(Pair& pair) {
  const btTransform& ta = world_[pair.a];
  const btTransform& tb = world_[pair.b];
  const CollisionPart& a = parts_[pair.a];
  const CollisionPart& b = parts_[pair.b];
  // A pair that touched at the last step most likely still does: the
  // cheap tests would only fail before GJK.
  if (pair.manifold->getNumContacts() == 0) {
    pair.gap = (ta.getOrigin() - tb.getOrigin()).length() - a.radius - b.radius;
    if (pair.gap <= threshold_ && !pair.axis.fuzzyZero()) {
      pair.gap = btMax(pair.gap, GapAlong(pair.axis, pair.a, pair.b));
    }
    if (pair.gap > threshold_)
      return;
  }
  btCollisionObjectWrapper wrap_a(nullptr, a.shape, bodies_[a.body_index].object, ta, -1, pair.a);
  btCollisionObjectWrapper wrap_b(nullptr, b.shape, bodies_[b.body_index].object, tb, -1, pair.b);
  btManifoldResult result(&wrap_a, &wrap_b);
  result.setPersistentManifold(pair.manifold);
  if (!MeasureCores(pair, &result))
    MeasurePenetration(pair, &result);
  if (pair.gap > threshold_) {
    // Apart: the old points go too, whatever their distance along their
    // old normals says.
    pair.manifold->clearManifold();
    return;
  }
  result.refreshContactPoints();
  for (int i = 0; i < pair.manifold->getNumContacts(); ++i) {
    pair.manifold->getContactPoint(i).m_combinedFriction = pair.friction;
  }
}

const Eigen::Vector3d* SelfCollision::WorldVertices(int part) {
  std::vector<Eigen::Vector3d>& out = world_vertices_[part];
  if (world_vertices_step_[part] != step_) {
    world_vertices_step_[part] = step_;
    const btTransform& t = world_[part];
    const btConvexHullShape& hull = *parts_[part].shape;
    out.resize(hull.getNumPoints());
    Eigen::Matrix3d rotation;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        rotation(r, c) = t.getBasis()[r][c];
    const Eigen::Vector3d origin(t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z());
    for (int i = 0; i < hull.getNumPoints(); ++i) {
      const btVector3& v = hull.getUnscaledPoints()[i];
      out[i] = rotation * Eigen::Vector3d(v.x(), v.y(), v.z()) + origin;
    }
  }
  return out.data();
}

bool SelfCollision::MeasureCores(Pair& pair, btManifoldResult* result) {
  const btConvexHullShape& a = *parts_[pair.a].shape;
  const btConvexHullShape& b = *parts_[pair.b].shape;
  const HullDistanceResult cores = HullDistance(
      WorldVertices(pair.a), a.getNumPoints(), WorldVertices(pair.b), b.getNumPoints(), &pair.warm);
  if (!cores.separated)
    return false;
  // The parts are the cores rounded by their margins: the same normal,
  // the distance less both margins.
  const Eigen::Vector3d normal = (cores.on_a - cores.on_b) / cores.distance;  // from b to a
  const double distance = cores.distance - a.getMargin() - b.getMargin();
  const Eigen::Vector3d on_b = cores.on_b + b.getMargin() * normal;
  pair.axis = btVector3(static_cast<btScalar>(normal.x()), static_cast<btScalar>(normal.y()),
                        static_cast<btScalar>(normal.z()));
  pair.gap = static_cast<btScalar>(std::max(distance, 0.0));
  if (distance >= threshold_)
    return true;
  const std::vector<FaceContact> face =
      FaceContacts(a, world_[pair.a], b, world_[pair.b], pair.axis,
                   static_cast<btScalar>(cores.distance), threshold_);
  if (face.empty()) {
    // The clipping found no area (a corner or an edge meets): the closest point.
    result->addContactPoint(
        pair.axis,
        btVector3(static_cast<btScalar>(on_b.x()), static_cast<btScalar>(on_b.y()),
                  static_cast<btScalar>(on_b.z())),
        static_cast<btScalar>(distance));
  }
  for (const FaceContact& point : face)
    result->addContactPoint(pair.axis, point.on_b, point.distance);
  return true;
}

void SelfCollision::MeasurePenetration(Pair& pair, btManifoldResult* result) {
  const CollisionPart& a = parts_[pair.a];
  const CollisionPart& b = parts_[pair.b];
  btGjkPairDetector gjk(a.shape, b.shape, &simplex_, &penetration_);
  btDiscreteCollisionDetectorInterface::ClosestPointInput input;
  input.m_transformA = world_[pair.a];
  input.m_transformB = world_[pair.b];
  gjk.getClosestPoints(input, *result, nullptr);
  pair.axis = gjk.getCachedSeparatingAxis();
  if (!pair.axis.fuzzyZero())
    pair.axis.normalize();
  pair.gap = 0;
}

void SelfCollision::Update() {
  // How far a body's points can have moved since the last Update: a point
  // at distance r from its origin moved at most |d origin| + r |d basis|.
  ++step_;
  for (Body& body : bodies_) {
    const btTransform& now = body.object->getWorldTransform();
    body.moved_origin = (now.getOrigin() - body.last.getOrigin()).length();
    body.moved_basis = FrobeniusDistance(now.getBasis(), body.last.getBasis());
    body.last = now;
  }
  for (size_t p = 0; p < parts_.size(); ++p) {
    const Body& body = bodies_[parts_[p].body_index];
    world_[p] = body.last * parts_[p].child;
    moved_[p] = body.moved_origin + parts_[p].reach * body.moved_basis + kRoundingAllowance;
  }
  for (Pair& pair : pairs_) {
    pair.gap -= moved_[pair.a] + moved_[pair.b];
    if (pair.gap > threshold_)
      continue;  // still apart: no contacts, none kept
    Measure(pair);
  }
}

}  // namespace molecube::sim
