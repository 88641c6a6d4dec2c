// The distance between two small convex polytopes (a creature's part cores,
// 8 or 10 vertices each), by GJK (Gilbert-Johnson-Keerthi) on their
// Minkowski difference, in double precision. It replaces Bullet's
// btGjkPairDetector for self-collision, which measured ~12,000 instructions
// a call on these shapes: its simplex solver is general, and it restarts
// from one point every call. Parts in contact stay in contact for many
// steps, and the closest features of two faces lying on each other form a
// triangle of the Minkowski difference: warm-started from last step's
// simplex, GJK here usually only confirms it (docs/simulation.md).
// Overlapping cores (penetration deeper than both margins) are not handled:
// the caller falls back to Bullet's GJK and EPA for those.
#pragma once

#include <Eigen/Core>

namespace molecube::sim {

// The closest features of the last query, as vertex index pairs (a in the
// first polytope, b in the second): where the next query of the pair starts.
struct HullWarmStart {
  int count = 0;  // 0 = none
  int a[3] = {0, 0, 0};
  int b[3] = {0, 0, 0};
};

struct HullDistanceResult {
  bool separated = false;  // false: the polytopes overlap (or touch within 1e-9 m)
  double distance = 0;     // between the polytopes, when separated
  Eigen::Vector3d on_a = Eigen::Vector3d::Zero();  // closest points, when separated
  Eigen::Vector3d on_b = Eigen::Vector3d::Zero();
  int iterations = 0;  // support queries made (for tests and the docs)
};

// Vertices in one common frame. warm may be null.
HullDistanceResult HullDistance(const Eigen::Vector3d* a, int a_count, const Eigen::Vector3d* b,
                                int b_count, HullWarmStart* warm);

}  // namespace molecube::sim
