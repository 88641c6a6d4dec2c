#include "worker/sim/group_bodies.h"

#include <algorithm>
#include <cassert>

#include <Eigen/Eigenvalues>
#include <LinearMath/btGeometryUtil.h>

#include "worker/sim/bullet_eigen.h"

namespace molecube::sim {

std::vector<Eigen::Vector3d> ShrunkPartVertices(PartKind kind, int orientation, double size,
                                                double margin) {
  const std::vector<Eigen::Vector3d> vertices =
      kind == PartKind::kPassiveCube
          ? CubeVertices(size)
          : HalfVertices(orientation, kind == PartKind::kPlusHalf ? Half::kPlus : Half::kMinus, size);
  btAlignedObjectArray<btVector3> points;
  for (const Eigen::Vector3d& v : vertices) points.push_back(ToBullet(v));
  btAlignedObjectArray<btVector3> planes;
  btGeometryUtil::getPlaneEquationsFromVertices(points, planes);
  for (int p = 0; p < planes.size(); ++p) planes[p][3] += static_cast<btScalar>(margin);
  btAlignedObjectArray<btVector3> shrunk;
  btGeometryUtil::getVerticesFromPlaneEquations(planes, shrunk);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < shrunk.size(); ++i) out.push_back(ToEigen(shrunk[i]));
  return out;
}

namespace {

// A right-handed orthonormal frame from a symmetric eigen-decomposition.
Eigen::Matrix3d RightHanded(Eigen::Matrix3d axes) {
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  return axes;
}

}  // namespace

CreatureBodies BuildCreatureBodies(const CreatureLayout& layout, const SimConfig& config) {
  const double size = config.module_size_m;
  const double margin = kCollisionMarginFraction * size;
  CreatureBodies bodies;
  std::vector<GroupBody>& groups = bodies.groups;
  groups.resize(layout.group_count);

  // Mass, centre of mass, then the inertia about it (parallel axis theorem).
  std::vector<Eigen::Vector3d> com(layout.group_count, Eigen::Vector3d::Zero());
  for (const Part& part : layout.parts) {
    groups[part.group].mass += part.mass.mass;
    com[part.group] += part.mass.mass * part.mass.centroid;
  }
  std::vector<Eigen::Matrix3d> inertia(layout.group_count, Eigen::Matrix3d::Zero());
  for (int g = 0; g < layout.group_count; ++g) com[g] /= groups[g].mass;
  for (const Part& part : layout.parts) {
    const Eigen::Vector3d r = part.mass.centroid - com[part.group];
    inertia[part.group] += part.mass.inertia +
                           part.mass.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() -
                                             r * r.transpose());
  }
  for (int g = 0; g < layout.group_count; ++g) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(inertia[g]);
    groups[g].principal_inertia = solver.eigenvalues();
    groups[g].frame.linear() = RightHanded(solver.eigenvectors());
    groups[g].frame.translation() = com[g];
    groups[g].shape = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/true,
                                                        /*initialChildCapacity=*/4);
  }

  for (const Part& part : layout.parts) {
    GroupBody& group = groups[part.group];
    const std::vector<Eigen::Vector3d> hull = ShrunkPartVertices(
        part.kind, part.kind == PartKind::kPassiveCube ? 0 : layout.orientation_of_module[part.module],
        size, margin);
    auto shape = std::make_unique<btConvexHullShape>();
    for (const Eigen::Vector3d& v : hull) shape->addPoint(ToBullet(v), /*recalculateLocalAabb=*/false);
    shape->recalcLocalAabb();
    shape->setMargin(static_cast<btScalar>(margin));
    Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
    placement.translation() = part.module_centre;
    const btTransform child = ToBullet(group.frame.inverse() * placement);
    group.shape->addChildShape(child, shape.get());
    double radius = 0.0;
    for (const Eigen::Vector3d& v : hull) radius = std::max(radius, v.norm());
    bodies.parts.push_back({shape.get(), child, radius + margin});
    group.children.push_back(std::move(shape));
  }
  return bodies;
}

}  // namespace molecube::sim
