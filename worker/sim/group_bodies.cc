#include "worker/sim/group_bodies.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <map>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "worker/sim/bullet_eigen.h"

namespace molecube::sim {

std::vector<Eigen::Vector3d> ShrunkPartVertices(PartKind kind, int orientation, double size,
                                                double margin) {
  const std::vector<Eigen::Vector3d> vertices =
      kind == PartKind::kPassiveCube
          ? CubeVertices(size)
          : HalfVertices(orientation, kind == PartKind::kPlusHalf ? Half::kPlus : Half::kMinus,
                         size);
  // Bullet's btGeometryUtil does this with an absolute tolerance of 1 cm,
  // far too coarse for 10 cm modules, so it is done here in double with a
  // tolerance relative to the size. The face planes n.x <= c: every plane
  // through three vertices with all vertices on one side.
  const double eps = 1e-9 * size;
  std::vector<std::pair<Eigen::Vector3d, double>> planes;
  const size_t n = vertices.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      for (size_t k = j + 1; k < n; ++k) {
        Eigen::Vector3d normal = (vertices[j] - vertices[i]).cross(vertices[k] - vertices[i]);
        if (normal.norm() < eps)
          continue;
        normal.normalize();
        double offset = normal.dot(vertices[i]);
        bool below = true, above = true;
        for (const Eigen::Vector3d& v : vertices) {
          below = below && normal.dot(v) <= offset + eps;
          above = above && normal.dot(v) >= offset - eps;
        }
        if (!below && !above)
          continue;
        if (!below) {
          normal = -normal;
          offset = -offset;
        }
        bool known = false;
        for (const auto& [nn, c] : planes)
          known = known || ((nn - normal).norm() < 1e-9 && std::abs(c - offset) < eps);
        if (!known)
          planes.emplace_back(normal, offset);
      }
  // Move every face inwards by the margin, and intersect the planes again.
  for (auto& plane : planes)
    plane.second -= margin;
  std::vector<Eigen::Vector3d> shrunk;
  for (size_t a = 0; a < planes.size(); ++a)
    for (size_t b = a + 1; b < planes.size(); ++b)
      for (size_t c = b + 1; c < planes.size(); ++c) {
        Eigen::Matrix3d m;
        m.row(0) = planes[a].first;
        m.row(1) = planes[b].first;
        m.row(2) = planes[c].first;
        if (std::abs(m.determinant()) < 1e-9)
          continue;
        const Eigen::Vector3d p =
            m.inverse() * Eigen::Vector3d(planes[a].second, planes[b].second, planes[c].second);
        bool inside = true;
        for (const auto& [nn, offset] : planes)
          inside = inside && nn.dot(p) <= offset + eps;
        bool known = false;
        for (const Eigen::Vector3d& q : shrunk)
          known = known || (q - p).norm() < eps;
        if (inside && !known)
          shrunk.push_back(p);
      }
  return shrunk;
}

namespace {

// A right-handed orthonormal frame from a symmetric eigen-decomposition.
Eigen::Matrix3d RightHanded(Eigen::Matrix3d axes) {
  if (axes.determinant() < 0)
    axes.col(2) = -axes.col(2);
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
  for (int g = 0; g < layout.group_count; ++g)
    com[g] /= groups[g].mass;
  for (const Part& part : layout.parts) {
    const Eigen::Vector3d r = part.mass.centroid - com[part.group];
    inertia[part.group] +=
        part.mass.inertia +
        part.mass.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  for (int g = 0; g < layout.group_count; ++g) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(inertia[g]);
    groups[g].principal_inertia = solver.eigenvalues();
    groups[g].frame.linear() = RightHanded(solver.eigenvectors());
    groups[g].frame.translation() = com[g];
    groups[g].shape = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/true,
                                                        /*initialChildCapacity=*/4);
  }

  std::map<std::pair<PartKind, int>, std::pair<btConvexHullShape*, double>>
      hull_of;  // and its radius
  for (const Part& part : layout.parts) {
    GroupBody& group = groups[part.group];
    const int orientation =
        part.kind == PartKind::kPassiveCube ? 0 : layout.orientation_of_module[part.module];
    auto [found, is_new] = hull_of.try_emplace({part.kind, orientation});
    if (is_new) {
      const std::vector<Eigen::Vector3d> hull =
          ShrunkPartVertices(part.kind, orientation, size, margin);
      auto shape = std::make_unique<btConvexHullShape>();
      for (const Eigen::Vector3d& v : hull)
        shape->addPoint(ToBullet(v), /*recalculateLocalAabb=*/false);
      shape->recalcLocalAabb();
      shape->setMargin(static_cast<btScalar>(margin));
      // Faces and planes, for the contact clipping of face_contacts.h.
      shape->initializePolyhedralFeatures();
      double radius = 0.0;
      for (const Eigen::Vector3d& v : hull)
        radius = std::max(radius, v.norm());
      found->second = {shape.get(), radius};
      bodies.hulls.push_back(std::move(shape));
    }
    const auto [shape, radius] = found->second;
    Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
    placement.linear() = part.axes;
    placement.translation() = part.module_centre;
    const btTransform child = ToBullet(group.frame.inverse() * placement);
    group.shape->addChildShape(child, shape);
    bodies.parts.push_back({shape, child, radius + margin});
  }
  return bodies;
}

}  // namespace molecube::sim
