#include "common/task_spec.h"

#include <cmath>

#include <fmt/format.h>

#include "common/range_check.h"

namespace molecube {

namespace {

constexpr struct {
  TaskType type;
  const char* name;
} kTaskNames[] = {
    {TaskType::kLocomotion, "LOCOMOTION"},
    {TaskType::kPush, "PUSH"},
    {TaskType::kTarget, "TARGET"},
    {TaskType::kTerrain, "TERRAIN"},
};

// The first non-empty error of the list, or "".
std::string FirstError(std::initializer_list<std::string> errors) {
  for (const std::string& error : errors)
    if (!error.empty())
      return error;
  return "";
}

std::string PushError(const PushSpec& p) {
  return FirstError({
      Positive("task.push.box_width_modules", p.box_width_modules, 20),
      Positive("task.push.box_depth_modules", p.box_depth_modules, 20),
      Positive("task.push.box_height_modules", p.box_height_modules, 20),
      Positive("task.push.box_mass_kg", p.box_mass_kg, 1000),
      OutOfRange("task.push.box_friction", p.box_friction, 0, 10),
      OutOfRange("task.push.gap_modules", p.gap_modules, 0, 100),
  });
}

std::string TargetError(const TargetSpec& t) {
  if (std::string error = Positive("task.target.distance_modules", t.distance_modules, 1000);
      !error.empty())
    return error;
  if (t.bearings_deg.size() > 16)
    return fmt::format("task.target.bearings_deg has {} bearings, at most 16",
                       t.bearings_deg.size());
  for (size_t i = 0; i < t.bearings_deg.size(); ++i) {
    const std::string name = fmt::format("task.target.bearings_deg[{}]", i);
    if (std::string error = OutOfRange(name.c_str(), t.bearings_deg[i], -180, 180); !error.empty())
      return error;
  }
  return "";
}

std::string TerrainError(const TerrainSpec& t) {
  if (t.kind != TerrainKind::kRough && t.kind != TerrainKind::kSteps)
    return fmt::format("task.terrain.kind = {} is not ROUGH or STEPS", static_cast<int>(t.kind));
  if (std::string error = FirstError({
          OutOfRange("task.terrain.roughness_modules", t.roughness_modules, 0, 5),
          OutOfRange("task.terrain.cell_modules", t.cell_modules, 0.25, 100),
          OutOfRange("task.terrain.extent_modules", t.extent_modules, 1, 1000),
          OutOfRange("task.terrain.step_height_modules", t.step_height_modules, 0, 5),
          OutOfRange("task.terrain.step_depth_modules", t.step_depth_modules, 0.5, 100),
          OutOfRange("task.terrain.step_count", t.step_count, 1, 1000),
          OutOfRange("task.terrain.step_gap_modules", t.step_gap_modules, 0, 100),
      });
      !error.empty())
    return error;
  // The heightfield is built for every evaluation: its grid stays small.
  const double nodes = 2 * std::ceil(t.extent_modules / t.cell_modules) + 1;
  if (t.kind == TerrainKind::kRough && nodes > kMaxTerrainNodesPerSide) {
    return fmt::format(
        "task.terrain.extent_modules = {} over cell_modules = {} makes {} nodes a side, above {}",
        t.extent_modules, t.cell_modules, nodes, kMaxTerrainNodesPerSide);
  }
  return "";
}

}  // namespace

double TargetSpec::BearingDeg(int trial) const {
  if (bearings_deg.empty())
    return kDefaultBearingsDeg[static_cast<size_t>(trial) % std::size(kDefaultBearingsDeg)];
  return bearings_deg[static_cast<size_t>(trial) % bearings_deg.size()];
}

const char* TaskName(TaskType type) {
  for (const auto& t : kTaskNames)
    if (t.type == type)
      return t.name;
  return "UNKNOWN";
}

std::optional<TaskType> ParseTaskName(std::string_view name) {
  for (const auto& t : kTaskNames)
    if (name == t.name)
      return t.type;
  return std::nullopt;
}

std::string TaskSpecError(const TaskSpec& spec) {
  if (!ParseTaskName(TaskName(spec.type)))
    return fmt::format("task.type = {} is not a known task", static_cast<int>(spec.type));
  // Only the chosen task's settings count; a task without settings has none.
  switch (spec.type) {
    case TaskType::kPush:
      return PushError(spec.push);
    case TaskType::kTarget:
      return TargetError(spec.target);
    case TaskType::kTerrain:
      return TerrainError(spec.terrain);
    default:
      return "";
  }
}

}  // namespace molecube
