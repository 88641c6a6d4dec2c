#include "common/tasks/terrain_spec.h"

#include <cmath>

#include <fmt/format.h>

#include "common/range_check.h"
#include "common/task_spec.h"
#include "molecube/v1/sim_config.pb.h"

namespace molecube {
namespace {

std::string Error(const TaskChoice& task) {
  const TerrainSpec& t = task.Get<TerrainSpec>();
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

TaskChoice FromProto(const google::protobuf::Message& message) {
  const auto& m = static_cast<const v1::TerrainSpec&>(message);
  TerrainSpec t;
  t.kind = static_cast<TerrainKind>(m.kind());
  t.seed = m.seed();
  t.roughness_modules = m.roughness_modules();
  t.cell_modules = m.cell_modules();
  t.extent_modules = m.extent_modules();
  t.step_height_modules = m.step_height_modules();
  t.step_depth_modules = m.step_depth_modules();
  t.step_count = ToInt(m.step_count());
  t.step_gap_modules = m.step_gap_modules();
  return TaskChoice::Of(t);
}

void ToProto(const TaskChoice& task, google::protobuf::Message* message) {
  const TerrainSpec& t = task.Get<TerrainSpec>();
  auto* m = static_cast<v1::TerrainSpec*>(message);
  m->set_kind(static_cast<v1::TerrainKind>(static_cast<int>(t.kind)));
  m->set_seed(t.seed);
  m->set_roughness_modules(t.roughness_modules);
  m->set_cell_modules(t.cell_modules);
  m->set_extent_modules(t.extent_modules);
  m->set_step_height_modules(t.step_height_modules);
  m->set_step_depth_modules(t.step_depth_modules);
  m->set_step_count(static_cast<uint32_t>(t.step_count));
  m->set_step_gap_modules(t.step_gap_modules);
}

const bool kRegistered = RegisterTaskKind({
    .name = TerrainSpec::kKind,
    .defaults =
        [] {
          return TaskChoice::Of(TerrainSpec{});
        },
    .error = Error,
    .from_proto = FromProto,
    .to_proto = ToProto,
});

}  // namespace
}  // namespace molecube
