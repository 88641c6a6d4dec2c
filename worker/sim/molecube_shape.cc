#include "worker/sim/molecube_shape.h"

#include <cmath>

namespace molecube::sim {

Eigen::Vector3d UnitAxis(int orientation) {
  const IntVec3 d = AxisOfOrientation(orientation);
  return Eigen::Vector3d(d[0], d[1], d[2]).normalized();
}

std::vector<Eigen::Vector3d> CubeVertices(double size) {
  std::vector<Eigen::Vector3d> corners;
  const double h = size / 2;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back((i & 1) ? h : -h, (i & 2) ? h : -h, (i & 4) ? h : -h);
  }
  return corners;
}

std::vector<Eigen::Vector3d> HalfVertices(int orientation, Half half, double size) {
  const IntVec3 di = AxisOfOrientation(orientation);
  const Eigen::Vector3d d(di[0], di[1], di[2]);
  const double side = half == Half::kPlus ? 1.0 : -1.0;
  std::vector<Eigen::Vector3d> vertices;
  // Corners c in {-h, h}^3 have d.c in {+-3h, +-h}: none lies on the plane.
  const std::vector<Eigen::Vector3d> corners = CubeVertices(size);
  for (const Eigen::Vector3d& c : corners) {
    if (side * d.dot(c) > 0)
      vertices.push_back(c);
  }
  // The plane d.x = 0 cuts exactly the 6 edges whose ends lie on opposite
  // sides; it cuts them at their midpoints (d.c = +-h at both ends).
  for (size_t i = 0; i < corners.size(); ++i) {
    for (size_t j = i + 1; j < corners.size(); ++j) {
      const bool is_edge = ((corners[i] - corners[j]).array() != 0).count() == 1;
      if (is_edge && d.dot(corners[i]) * d.dot(corners[j]) < 0) {
        vertices.push_back((corners[i] + corners[j]) / 2);
      }
    }
  }
  return vertices;
}

MassProperties HalfMassProperties(int orientation, Half half, double size, double mass) {
  const Eigen::Vector3d axis = UnitAxis(orientation) * (half == Half::kPlus ? 1.0 : -1.0);
  MassProperties p;
  p.mass = mass;
  p.centroid = axis * (13.0 / (32.0 * std::sqrt(3.0)) * size);
  const double s2 = size * size;
  const double axial = mass * s2 / 6.0;
  const double transverse = mass * s2 * 343.0 / 3072.0;
  // I = transverse * 1 + (axial - transverse) * a a^T
  p.inertia =
      transverse * Eigen::Matrix3d::Identity() + (axial - transverse) * axis * axis.transpose();
  return p;
}

MassProperties CubeMassProperties(double size, double mass) {
  MassProperties p;
  p.mass = mass;
  p.inertia = Eigen::Matrix3d::Identity() * (mass * size * size / 6.0);
  return p;
}

}  // namespace molecube::sim
