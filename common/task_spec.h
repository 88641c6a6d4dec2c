// What the creature is asked to do, and each task's settings: the C++
// mirror of molecube.v1.TaskSpec, whose comments give every field's unit
// and range (the defaults here equal the schema's). The runtime side, the
// scene and the score, is worker/sim/task.h; docs/tasks.md describes each.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace molecube {

// The values are the schema's (molecube.v1.TaskType).
enum class TaskType { kLocomotion = 0, kPush = 1, kTarget = 2, kTerrain = 3 };

struct PushSpec {
  double box_width_modules = 2.0;
  double box_depth_modules = 1.0;
  double box_height_modules = 1.0;
  double box_mass_kg = 0.5;
  double box_friction = 0.8;
  double gap_modules = 0.5;
  friend bool operator==(const PushSpec&, const PushSpec&) = default;
};

struct TargetSpec {
  double distance_modules = 5.0;
  std::vector<double> bearings_deg;  // empty: kDefaultBearingsDeg
  // The bearing of trial `trial` (degrees from +y towards +x).
  double BearingDeg(int trial) const;
  friend bool operator==(const TargetSpec&, const TargetSpec&) = default;
};
inline constexpr double kDefaultBearingsDeg[] = {-60.0, 60.0};

enum class TerrainKind { kRough = 0, kSteps = 1 };

struct TerrainSpec {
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

struct TaskSpec {
  TaskType type = TaskType::kLocomotion;
  PushSpec push;
  TargetSpec target;
  TerrainSpec terrain;
  friend bool operator==(const TaskSpec&, const TaskSpec&) = default;
};

// "LOCOMOTION", "PUSH", "TARGET", "TERRAIN" (the schema's names).
const char* TaskName(TaskType type);
std::optional<TaskType> ParseTaskName(std::string_view name);

// "" when the chosen task's settings are within their ranges, else the
// first that is not, by its field name in the config ("task.push.box_mass_kg
// = -1 is outside (0, 1000]").
std::string TaskSpecError(const TaskSpec& spec);

}  // namespace molecube
