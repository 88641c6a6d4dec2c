// The TERRAIN task's grounds (ground_surface.h): a seeded heightfield, as
// RoboGen's rough terrain and Revolve2's rugged one, and a staircase
// climbing along +y. Both are functions of their settings alone, so every
// creature of a run, on any worker, meets the same ground.
#pragma once

#include <vector>

#include "common/tasks/terrain_spec.h"
#include "worker/sim/ground_surface.h"

namespace molecube::sim {

// Heights drawn uniformly in [0, roughness] at the nodes of a square grid
// centred on the origin, smoothed by a uniform quadratic B-spline over
// them; 0 from half a cell beyond the grid's border. The ground and its normal are
// continuous everywhere (bilinear facets turned the normal under a sliding
// contact by up to 28° in one step at the shipped roughness, and made the
// evolved gaits chaotic), and every height is a weighted mean of nodes, so
// it stays within [0, roughness].
class RoughTerrain final : public GroundSurface {
 public:
  // Reads seed, roughness_modules, cell_modules, extent_modules: a setting
  // it comes to read must join terrain_cache.cc's key. Tasks take theirs
  // from SharedRoughTerrain (terrain_cache.h), built once per process.
  RoughTerrain(const TerrainSpec& spec, double module_size_m);
  double Height(double x, double y) const override;
  Eigen::Vector3d Normal(double x, double y) const override;
  double MaxHeight() const override { return max_height_; }

 private:
  // Node (i, j) counts from the grid's corner at (-half, -half) cells.
  double Node(int i, int j) const;
  int half_ = 0;     // cells from the origin to the border, each way
  double cell_ = 0;  // m
  double max_height_ = 0;
  std::vector<double> heights_;  // (2 half + 1)^2, row j-major
};

// step_count steps of step_height, each step_depth deep along +y, the
// first riser at y = first_riser_y (m). A heightfield holds no vertical
// face: each riser rises over kRiserRun of a module before its step.
class Staircase final : public GroundSurface {
 public:
  static constexpr double kRiserRun = 0.1;  // module units
  Staircase(const TerrainSpec& spec, double module_size_m, double first_riser_y);
  double Height(double x, double y) const override;
  Eigen::Vector3d Normal(double x, double y) const override;
  double MaxHeight() const override { return count_ * rise_; }
  double first_riser_y() const { return first_; }

 private:
  double first_, rise_, depth_, run_;  // m
  int count_;
};

}  // namespace molecube::sim
