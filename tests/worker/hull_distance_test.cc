// GJK between part hulls: exact on configurations with a known answer and,
// on random poses, equal to a brute-force distance; warm starts that only
// confirm a resting contact.
#include "worker/sim/hull_distance.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "worker/sim/creature_layout.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/molecube_shape.h"

namespace molecube::sim {
namespace {

using Eigen::Vector3d;

std::vector<Vector3d> Moved(std::vector<Vector3d> vertices, const Eigen::Isometry3d& pose) {
  for (Vector3d& v : vertices)
    v = pose * v;
  return vertices;
}

HullDistanceResult Distance(const std::vector<Vector3d>& a, const std::vector<Vector3d>& b,
                            HullWarmStart* warm = nullptr) {
  return HullDistance(a.data(), static_cast<int>(a.size()), b.data(), static_cast<int>(b.size()),
                      warm);
}

Eigen::Isometry3d Translation(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Vector3d(x, y, z);
  return t;
}

TEST(HullDistance, FaceToFaceCubesAreTheGapApart) {
  const std::vector<Vector3d> cube = CubeVertices(0.1);
  const HullDistanceResult r = Distance(cube, Moved(cube, Translation(0.13, 0.02, 0.01)));
  ASSERT_TRUE(r.separated);
  EXPECT_NEAR(r.distance, 0.03, 1e-12);
  EXPECT_NEAR(r.on_a.x(), 0.05, 1e-12);
  EXPECT_NEAR(r.on_b.x(), 0.08, 1e-12);
}

TEST(HullDistance, CornerToCornerIsTheDiagonalOfTheGap) {
  const std::vector<Vector3d> cube = CubeVertices(0.1);
  const HullDistanceResult r = Distance(cube, Moved(cube, Translation(0.13, 0.13, 0.13)));
  ASSERT_TRUE(r.separated);
  EXPECT_NEAR(r.distance, std::sqrt(3.0) * 0.03, 1e-12);
  EXPECT_NEAR((r.on_a - Vector3d(0.05, 0.05, 0.05)).norm(), 0, 1e-12);
}

TEST(HullDistance, OverlappingHullsAreNotSeparated) {
  const std::vector<Vector3d> cube = CubeVertices(0.1);
  EXPECT_FALSE(Distance(cube, Moved(cube, Translation(0.05, 0.01, 0))).separated);
  EXPECT_FALSE(Distance(cube, cube).separated);
}

// Every part hull a creature can have: the cube and both halves in the
// four orientations.
std::vector<std::vector<Vector3d>> AllHulls() {
  std::vector<std::vector<Vector3d>> hulls = {
      ShrunkPartVertices(PartKind::kPassiveCube, 0, 0.1, 0.004)};
  for (int o = 0; o < 4; ++o) {
    hulls.push_back(ShrunkPartVertices(PartKind::kMinusHalf, o, 0.1, 0.004));
    hulls.push_back(ShrunkPartVertices(PartKind::kPlusHalf, o, 0.1, 0.004));
  }
  return hulls;
}

// The exact distance from the origin to the convex hull of points outside
// it: the nearest of all triangles of points (the hull's nearest face is one
// of them; no other triangle is nearer). Slow: for tests only.
double SegmentDistance(const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double t = std::clamp(-a.dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab).norm();
}
double TriangleDistance(const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  double best = std::min({SegmentDistance(a, b), SegmentDistance(b, c), SegmentDistance(a, c)});
  Vector3d n = (b - a).cross(c - a);
  if (n.squaredNorm() < 1e-30)
    return best;
  n.normalize();
  const Vector3d p = a.dot(n) * n;  // the origin projected on the plane
  const Vector3d e0 = b - a, e1 = c - a, q = p - a;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1);
  const double den = d00 * d11 - d01 * d01;
  const double v = (d11 * q.dot(e0) - d01 * q.dot(e1)) / den;
  const double w = (d00 * q.dot(e1) - d01 * q.dot(e0)) / den;
  if (v >= 0 && w >= 0 && v + w <= 1)
    best = std::min(best, std::abs(a.dot(n)));
  return best;
}

TEST(HullDistance, EqualsBruteForceOnRandomPoses) {
  const auto hulls = AllHulls();
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> unit(-1, 1);
  auto random_pose = [&](double reach) {
    Eigen::Quaterniond q(unit(rng), unit(rng), unit(rng), unit(rng));
    q.normalize();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = q.toRotationMatrix();
    pose.translation() = reach * Vector3d(unit(rng), unit(rng), unit(rng));
    return pose;
  };
  int separated = 0, overlapping = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const auto a = Moved(hulls[trial % hulls.size()], random_pose(0.01));
    const auto b = Moved(hulls[(trial / hulls.size()) % hulls.size()], random_pose(0.1));
    std::vector<Vector3d> difference;
    for (const Vector3d& x : a)
      for (const Vector3d& y : b)
        difference.push_back(x - y);
    const HullDistanceResult ours = Distance(a, b);
    if (ours.separated) {
      double exact = INFINITY;
      for (size_t i = 0; i < difference.size(); ++i)
        for (size_t j = i + 1; j < difference.size(); ++j)
          for (size_t k = j + 1; k < difference.size(); ++k)
            exact = std::min(exact, TriangleDistance(difference[i], difference[j], difference[k]));
      EXPECT_NEAR(ours.distance, exact, 1e-12) << "trial " << trial;
      EXPECT_NEAR((ours.on_a - ours.on_b).norm(), ours.distance, 1e-12) << "trial " << trial;
      ++separated;
    } else {
      // Overlap: no direction separates the hulls, so the difference's
      // extent along every direction spans the origin.
      for (int k = 0; k < 500; ++k) {
        const Vector3d d = Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
        double low = INFINITY, high = -INFINITY;
        for (const Vector3d& m : difference)
          low = std::min(low, d.dot(m)), high = std::max(high, d.dot(m));
        ASSERT_LE(low, 1e-12) << "trial " << trial;
        ASSERT_GE(high, -1e-12) << "trial " << trial;
      }
      ++overlapping;
    }
  }
  EXPECT_GT(separated, 30);
  EXPECT_GT(overlapping, 30);
}

TEST(HullDistance, WarmStartOnlyConfirmsARestingContact) {
  const std::vector<Vector3d> cube = CubeVertices(0.1);
  const std::vector<Vector3d> other = Moved(cube, Translation(0.101, 0.03, -0.02));
  HullWarmStart warm;
  const HullDistanceResult cold = Distance(cube, other, &warm);
  ASSERT_TRUE(cold.separated);
  EXPECT_GT(warm.count, 0);
  const HullDistanceResult again = Distance(cube, other, &warm);
  ASSERT_TRUE(again.separated);
  EXPECT_NEAR(again.distance, 0.001, 1e-12);
  EXPECT_EQ(again.iterations, 1);
  EXPECT_LT(again.iterations, cold.iterations);
}

}  // namespace
}  // namespace molecube::sim
