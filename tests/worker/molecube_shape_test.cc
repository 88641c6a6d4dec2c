// The halves' geometry and the closed-form mass properties, checked against
// a numerical integration over the cube.
#include "worker/sim/molecube_shape.h"

#include <gtest/gtest.h>

#include "worker/sim/group_bodies.h"

namespace molecube::sim {
namespace {

TEST(MoleculeShape, HalvesHaveTenVerticesOnTheirSide) {
  for (int o = 0; o < 4; ++o) {
    const Eigen::Vector3d d = UnitAxis(o);
    for (Half half : {Half::kPlus, Half::kMinus}) {
      const auto vertices = HalfVertices(o, half, 1.0);
      ASSERT_EQ(vertices.size(), 10u);
      int on_plane = 0;
      for (const Eigen::Vector3d& v : vertices) {
        const double side = d.dot(v) * (half == Half::kPlus ? 1 : -1);
        EXPECT_GE(side, -1e-12);
        on_plane += std::abs(side) < 1e-12;
      }
      EXPECT_EQ(on_plane, 6);  // the hexagon of edge midpoints
    }
  }
}

TEST(MoleculeShape, MassPropertiesMatchNumericalIntegration) {
  const int k = 80;
  const double size = 0.1, mass = 0.2;
  for (int o = 0; o < 4; ++o) {
    const Eigen::Vector3d d = UnitAxis(o);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j)
        for (int l = 0; l < k; ++l) {
          const Eigen::Vector3d p((i + 0.5) / k - 0.5, (j + 0.5) / k - 0.5, (l + 0.5) / k - 0.5);
          if (d.dot(p) > 0)
            points.push_back(p * size);
        }
    for (const auto& p : points)
      sum += p;
    const Eigen::Vector3d centroid = sum / points.size();
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    const double m = mass / points.size();
    for (const auto& p : points) {
      const Eigen::Vector3d r = p - centroid;
      inertia += m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    }
    const MassProperties exact = HalfMassProperties(o, Half::kPlus, size, mass);
    EXPECT_LT((exact.centroid - centroid).norm(), 1e-4 * size) << o;
    EXPECT_LT((exact.inertia - inertia).norm(), 2e-3 * exact.inertia.norm()) << o;
    const MassProperties minus = HalfMassProperties(o, Half::kMinus, size, mass);
    EXPECT_LT((minus.centroid + exact.centroid).norm(), 1e-15);
  }
}

TEST(MoleculeShape, ShrunkHullKeepsFacesAtMarginDepth) {
  // The collision hull plus its margin must reach exactly the cube's faces.
  const double size = 0.1, margin = 0.004;
  const auto hull = ShrunkPartVertices(PartKind::kPassiveCube, 0, size, margin);
  ASSERT_EQ(hull.size(), 8u);
  for (const Eigen::Vector3d& v : hull)
    EXPECT_NEAR(v.cwiseAbs().maxCoeff() + margin, size / 2, 1e-6);
  const auto half = ShrunkPartVertices(PartKind::kPlusHalf, 2, size, margin);
  EXPECT_EQ(half.size(), 10u);
}

}  // namespace
}  // namespace molecube::sim
