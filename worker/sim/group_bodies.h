// The Bullet collision shape and the mass properties of each rigid group of
// a creature, shared by both world representations. A group's frame is at
// its centre of mass on its principal axes (Bullet requires it); each part
// is a child of the group's compound shape. Owned by the world that uses it.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <btBulletDynamicsCommon.h>

#include "common/sim_config.h"
#include "worker/sim/creature_layout.h"

namespace molecube::sim {

// Every collision shape is rounded by this margin, a fraction of the module
// size; the hulls are shrunk by it first so that flat faces stay where the
// model puts them (docs/simulation.md gives the error at edges and corners).
inline constexpr double kCollisionMarginFraction = 0.04;

struct GroupBody {
  double mass = 0.0;
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();  // group frame -> world at assembly
  std::unique_ptr<btCompoundShape> shape;                   // its parts, children of hulls below
};

// One part's collision hull, where it sits in its group, and its reach.
struct PartShape {
  const btConvexHullShape* shape = nullptr;  // owned by CreatureBodies::hulls
  btTransform child;                         // part frame (module centre) in the group frame
  double radius = 0.0;  // bounding sphere about the module centre, margin included
};

struct CreatureBodies {
  std::vector<GroupBody> groups;  // as layout groups
  std::vector<PartShape> parts;   // as layout.parts
  // One hull per distinct part shape (a passive cube, or a half of a given
  // orientation), shared by the parts that have it: the faces the contact
  // clipping needs are found once per shape, not once per part.
  std::vector<std::unique_ptr<btConvexHullShape>> hulls;
};

CreatureBodies BuildCreatureBodies(const CreatureLayout& layout, const SimConfig& config);

// The collision hull of one part in module-local coordinates, before the
// margin: the part's vertices with every face moved inwards by `margin`.
std::vector<Eigen::Vector3d> ShrunkPartVertices(PartKind kind, int orientation, double size,
                                                double margin);

}  // namespace molecube::sim
