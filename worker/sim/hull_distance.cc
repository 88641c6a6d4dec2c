#include "worker/sim/hull_distance.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace molecube::sim {

namespace {

using Eigen::Vector3d;

// Closer than this (m), the polytopes count as overlapping: the contact
// normal would be noise.
constexpr double kTouching = 1e-9;
// GJK stops when the support point would shorten the squared distance by
// less than this fraction: far below float precision, where the result goes.
constexpr double kRelativeTolerance = 1e-10;
// A polytope pair has at most 10 x 10 Minkowski vertices; GJK visits each at
// most once, so this bound only guards against a numerical cycle.
constexpr int kMaxIterations = 100;

// A vertex of the Minkowski difference A - B: a[ia] - b[ib].
struct Vertex {
  Vector3d w;
  int ia = 0, ib = 0;
};

// Up to 4 vertices with the barycentric weights of the point closest to
// the origin; only vertices with a positive weight are kept.
// NOLINTNEXTLINE(bugprone-reserved-identifier): clang-tidy 14 flags the implicit copy of v[4]
struct Simplex {
  Vertex v[4];
  double weight[4] = {0, 0, 0, 0};
  int count = 0;

  Vector3d Closest() const {
    Vector3d p = Vector3d::Zero();
    for (int i = 0; i < count; ++i)
      p += weight[i] * v[i].w;
    return p;
  }
};

Simplex Point(const Vertex& a) {
  Simplex s;
  s.v[0] = a;
  s.weight[0] = 1;
  s.count = 1;
  return s;
}

Simplex Segment(const Vertex& a, const Vertex& b) {
  const Vector3d ab = b.w - a.w;
  const double t = -a.w.dot(ab);
  if (t <= 0)
    return Point(a);
  const double length2 = ab.squaredNorm();
  if (t >= length2)
    return Point(b);
  const double u = t / length2;
  Simplex s;
  s.v[0] = a;
  s.v[1] = b;
  s.weight[0] = 1 - u;
  s.weight[1] = u;
  s.count = 2;
  return s;
}

// The closest of several candidate sub-simplices.
const Simplex& Nearest(const Simplex& x, const Simplex& y) {
  return x.Closest().squaredNorm() <= y.Closest().squaredNorm() ? x : y;
}

// The point of triangle abc closest to the origin, by its Voronoi regions
// (Ericson, Real-Time Collision Detection, 5.1.5).
Simplex Triangle(const Vertex& a, const Vertex& b, const Vertex& c) {
  const Vector3d ab = b.w - a.w, ac = c.w - a.w;
  const double d1 = -ab.dot(a.w), d2 = -ac.dot(a.w);
  if (d1 <= 0 && d2 <= 0)
    return Point(a);
  const double d3 = -ab.dot(b.w), d4 = -ac.dot(b.w);
  if (d3 >= 0 && d4 <= d3)
    return Point(b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
    return Segment(a, b);
  const double d5 = -ab.dot(c.w), d6 = -ac.dot(c.w);
  if (d6 >= 0 && d5 <= d6)
    return Point(c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
    return Segment(a, c);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return Segment(b, c);
  const double sum = va + vb + vc;  // |ab x ac|^2
  if (sum <= 1e-12 * ab.squaredNorm() * ac.squaredNorm()) {
    // Degenerate (collinear): the nearest of its edges.
    const Simplex e1 = Segment(a, b), e2 = Segment(a, c), e3 = Segment(b, c);
    return Nearest(Nearest(e1, e2), e3);
  }
  Simplex s;
  s.v[0] = a;
  s.v[1] = b;
  s.v[2] = c;
  s.weight[1] = vb / sum;
  s.weight[2] = vc / sum;
  s.weight[0] = 1 - s.weight[1] - s.weight[2];
  s.count = 3;
  return s;
}

// The point of tetrahedron abcd closest to the origin: the nearest of the
// faces the origin lies outside of; inside all four, they overlap
// (Ericson 5.1.6). A flat tetrahedron has no inside: all faces count.
Simplex Tetrahedron(const Vertex& a, const Vertex& b, const Vertex& c, const Vertex& d,
                    bool* inside) {
  const Vertex* faces[4][4] = {
      {&a, &b, &c, &d}, {&a, &c, &d, &b}, {&a, &d, &b, &c}, {&b, &d, &c, &a}};
  *inside = true;
  Simplex best;
  double best_distance2 = std::numeric_limits<double>::infinity();
  for (const auto& face : faces) {
    const Vector3d& p = face[0]->w;
    const Vector3d normal = (face[1]->w - p).cross(face[2]->w - p);
    const double origin_side = -p.dot(normal);
    const double other_side = (face[3]->w - p).dot(normal);
    const bool flat = std::abs(other_side) <= 1e-10 * normal.norm() * (face[3]->w - p).norm();
    if (!flat && origin_side * other_side >= 0)
      continue;
    *inside = false;
    const Simplex candidate = Triangle(*face[0], *face[1], *face[2]);
    const double distance2 = candidate.Closest().squaredNorm();
    if (distance2 < best_distance2) {
      best = candidate;
      best_distance2 = distance2;
    }
  }
  return best;
}

// Reduces a simplex to the sub-simplex nearest the origin.
Simplex Reduce(const Simplex& s, bool* inside) {
  *inside = false;
  switch (s.count) {
    case 1:
      return Point(s.v[0]);
    case 2:
      return Segment(s.v[0], s.v[1]);
    case 3:
      return Triangle(s.v[0], s.v[1], s.v[2]);
    default:
      return Tetrahedron(s.v[0], s.v[1], s.v[2], s.v[3], inside);
  }
}

}  // namespace

HullDistanceResult HullDistance(const Eigen::Vector3d* a, int a_count, const Eigen::Vector3d* b,
                                int b_count, HullWarmStart* warm) {
  HullDistanceResult result;
  // The Minkowski vertex farthest along d: a's farthest minus b's nearest.
  auto support = [&](const Vector3d& d) {
    Vertex v;
    double high = -std::numeric_limits<double>::infinity();
    double low = std::numeric_limits<double>::infinity();
    for (int i = 0; i < a_count; ++i) {
      const double x = d.dot(a[i]);
      if (x > high)
        high = x, v.ia = i;
    }
    for (int j = 0; j < b_count; ++j) {
      const double x = d.dot(b[j]);
      if (x < low)
        low = x, v.ib = j;
    }
    v.w = a[v.ia] - b[v.ib];
    ++result.iterations;
    return v;
  };

  Simplex simplex;
  if (warm != nullptr && warm->count > 0) {
    for (int k = 0; k < warm->count; ++k) {
      simplex.v[k] = {a[warm->a[k]] - b[warm->b[k]], warm->a[k], warm->b[k]};
    }
    simplex.count = warm->count;
  } else {
    simplex = Point(support(b[0] - a[0]));
  }
  bool inside = false;
  simplex = Reduce(simplex, &inside);
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const Vector3d v = simplex.Closest();
    const double distance2 = v.squaredNorm();
    if (distance2 < kTouching * kTouching) {
      if (warm != nullptr)
        warm->count = 0;
      return result;
    }
    const Vertex w = support(-v);
    if (distance2 - v.dot(w.w) <= kRelativeTolerance * distance2)
      break;
    bool known = false;
    for (int k = 0; k < simplex.count; ++k) {
      known = known || (simplex.v[k].ia == w.ia && simplex.v[k].ib == w.ib);
    }
    if (known)
      break;
    Simplex grown = simplex;
    grown.v[grown.count++] = w;
    grown = Reduce(grown, &inside);
    if (inside) {
      if (warm != nullptr)
        warm->count = 0;
      return result;
    }
    // Each step must bring the simplex nearer; when rounding stops that,
    // the last one is as near as double precision gets.
    if (grown.Closest().squaredNorm() >= distance2)
      break;
    simplex = grown;
  }
  result.separated = true;
  for (int k = 0; k < simplex.count; ++k) {
    result.on_a += simplex.weight[k] * a[simplex.v[k].ia];
    result.on_b += simplex.weight[k] * b[simplex.v[k].ib];
  }
  result.distance = simplex.Closest().norm();
  if (warm != nullptr) {
    warm->count = simplex.count;
    for (int k = 0; k < simplex.count; ++k) {
      warm->a[k] = simplex.v[k].ia;
      warm->b[k] = simplex.v[k].ib;
    }
  }
  return result;
}

}  // namespace molecube::sim
