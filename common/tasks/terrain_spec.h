// TERRAIN's settings: the C++ mirror of molecube.v1.TerrainSpec, whose
// comments give each field's unit and range (the defaults here equal the
// schema's). The task itself is worker/sim/tasks/terrain_task.h.
#pragma once

#include <cstdint>

namespace molecube {

enum class TerrainKind { kRough = 0, kSteps = 1 };

struct TerrainSpec {
  static constexpr const char* kKind = "TERRAIN";
  TerrainKind kind = TerrainKind::kRough;
  uint64_t seed = 1;
  double roughness_modules = 0.25;
  double cell_modules = 1.0;
  double extent_modules = 40.0;
  double step_height_modules = 0.25;
  double step_depth_modules = 2.0;
  int step_count = 10;
  double step_gap_modules = 0.5;
  friend bool operator==(const TerrainSpec&, const TerrainSpec&) = default;
};

// ROUGH's grid: 2 ceil(extent / cell) + 1 nodes a side at most.
inline constexpr int kMaxTerrainNodesPerSide = 1001;

}  // namespace molecube
