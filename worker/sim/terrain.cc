#include "worker/sim/terrain.h"

#include <algorithm>
#include <cmath>

#include "common/rng.h"

namespace molecube::sim {

RoughTerrain::RoughTerrain(const TerrainSpec& spec, double module_size_m)
    : half_(static_cast<int>(std::ceil(spec.extent_modules / spec.cell_modules))),
      cell_(spec.cell_modules * module_size_m) {
  const int n = 2 * half_ + 1;
  heights_.assign(static_cast<size_t>(n) * n, 0.0);
  Rng rng(spec.seed);
  const double amplitude = spec.roughness_modules * module_size_m;
  for (int j = 1; j + 1 < n; ++j) {
    for (int i = 1; i + 1 < n; ++i) {
      const double h = amplitude * rng.UniformReal();
      heights_[static_cast<size_t>(j) * n + i] = h;
      max_height_ = std::max(max_height_, h);
    }
  }
}

double RoughTerrain::Node(int i, int j) const {
  const int n = 2 * half_ + 1;
  if (i < 0 || j < 0 || i >= n || j >= n)
    return 0.0;
  return heights_[static_cast<size_t>(j) * n + i];
}

namespace {
// Where (x, y) falls on the quadratic B-spline: the node nearest it, (i, j),
// and the weights of nodes i - 1, i, i + 1 (and j's) there, with their
// derivatives along x (and y) per unit of the grid.
struct SplinePoint {
  int i, j;
  double wx[3], wy[3], dx[3], dy[3];
};
void Weights(double t, double* w, double* d) {
  w[0] = 0.5 * (1 - t) * (1 - t);
  w[1] = 0.5 + t * (1 - t);
  w[2] = 0.5 * t * t;
  d[0] = t - 1;
  d[1] = 1 - 2 * t;
  d[2] = t;
}
SplinePoint Locate(double x, double y, double cell, int half) {
  const double u = x / cell + half + 0.5;
  const double v = y / cell + half + 0.5;
  const double fi = std::floor(u);
  const double fj = std::floor(v);
  // Far outside the grid the ground is flat; clamping keeps the ints sane.
  const double limit = 4.0 * half + 4.0;
  SplinePoint p;
  p.i = static_cast<int>(std::clamp(fi, -limit, limit));
  p.j = static_cast<int>(std::clamp(fj, -limit, limit));
  Weights(u - fi, p.wx, p.dx);
  Weights(v - fj, p.wy, p.dy);
  return p;
}
}  // namespace

double RoughTerrain::Height(double x, double y) const {
  const SplinePoint p = Locate(x, y, cell_, half_);
  double h = 0;
  for (int b = 0; b < 3; ++b)
    for (int a = 0; a < 3; ++a)
      h += p.wx[a] * p.wy[b] * Node(p.i - 1 + a, p.j - 1 + b);
  return h;
}

Eigen::Vector3d RoughTerrain::Normal(double x, double y) const {
  const SplinePoint p = Locate(x, y, cell_, half_);
  double dx = 0, dy = 0;
  for (int b = 0; b < 3; ++b) {
    for (int a = 0; a < 3; ++a) {
      const double h = Node(p.i - 1 + a, p.j - 1 + b);
      dx += p.dx[a] * p.wy[b] * h;
      dy += p.wx[a] * p.dy[b] * h;
    }
  }
  return Eigen::Vector3d(-dx / cell_, -dy / cell_, 1.0).normalized();
}

Staircase::Staircase(const TerrainSpec& spec, double module_size_m, double first_riser_y)
    : first_(first_riser_y),
      rise_(spec.step_height_modules * module_size_m),
      depth_(spec.step_depth_modules * module_size_m),
      run_(kRiserRun * module_size_m),
      count_(spec.step_count) {}

double Staircase::Height(double, double y) const {
  // Riser k (0-based) rises from k * rise to (k + 1) * rise over
  // [first + k * depth - run, first + k * depth].
  const double from = y - first_ + run_;
  if (from <= 0)
    return 0.0;
  const double k = std::floor(from / depth_);
  if (k >= count_)
    return count_ * rise_;
  const double into = from - k * depth_;  // along step k's riser, then its tread
  return k * rise_ + rise_ * std::min(1.0, into / run_);
}

Eigen::Vector3d Staircase::Normal(double, double y) const {
  const double from = y - first_ + run_;
  if (from <= 0)
    return Eigen::Vector3d::UnitZ();
  const double k = std::floor(from / depth_);
  if (k >= count_ || from - k * depth_ >= run_)
    return Eigen::Vector3d::UnitZ();
  return Eigen::Vector3d(0, -rise_ / run_, 1.0).normalized();
}

}  // namespace molecube::sim
