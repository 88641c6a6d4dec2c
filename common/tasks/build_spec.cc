#include "common/tasks/build_spec.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "common/portable_math.h"
#include "common/range_check.h"
#include "common/rng.h"
#include "common/task_spec.h"
#include "common/tasks/stage_codec.h"
#include "molecube/v1/sim_config.pb.h"

namespace molecube {
namespace {

constexpr int kMostBlocks = 8;
// Touching faces are not an overlap: a stack's blocks meet exactly.
constexpr double kOverlapSlack = 1e-6;  // module units

// The corners of a block's footprint (module units), counter-clockwise.
std::array<std::array<double, 2>, 4> Footprint(const BlockPose& pose, double size) {
  const double yaw = pose.yaw_deg * std::numbers::pi / 180;
  const double c = portable::Cos(yaw) * size / 2, s = portable::Sin(yaw) * size / 2;
  const double x = pose.x_modules, y = pose.y_modules;
  return {{{x + c - s, y + s + c},
           {x - c - s, y - s + c},
           {x - c + s, y - s - c},
           {x + c + s, y + s - c}}};
}

// Whether two cubes of edge `size` share any volume (separating axes: the
// footprints' edge normals, and z).
bool Overlap(const BlockPose& a, const BlockPose& b, double size) {
  if (a.z_modules + size <= b.z_modules + kOverlapSlack ||
      b.z_modules + size <= a.z_modules + kOverlapSlack)
    return false;
  const auto fa = Footprint(a, size), fb = Footprint(b, size);
  for (const auto* f : {&fa, &fb}) {
    for (int e = 0; e < 2; ++e) {
      const double nx = (*f)[e + 1][0] - (*f)[e][0], ny = (*f)[e + 1][1] - (*f)[e][1];
      constexpr double kInf = std::numeric_limits<double>::infinity();
      double min_a = kInf, max_a = -kInf, min_b = kInf, max_b = -kInf;
      for (int k = 0; k < 4; ++k) {
        const double pa = nx * fa[k][0] + ny * fa[k][1], pb = nx * fb[k][0] + ny * fb[k][1];
        min_a = std::min(min_a, pa);
        max_a = std::max(max_a, pa);
        min_b = std::min(min_b, pb);
        max_b = std::max(max_b, pb);
      }
      const double slack = kOverlapSlack * size;  // the axis is `size` long
      if (max_a <= min_b + slack || max_b <= min_a + slack)
        return false;
    }
  }
  return true;
}

std::string PoseError(const std::string& name, const BlockPose& p) {
  return FirstError({
      OutOfRange((name + ".x_modules").c_str(), p.x_modules, -100, 100),
      OutOfRange((name + ".y_modules").c_str(), p.y_modules, -100, 100),
      OutOfRange((name + ".z_modules").c_str(), p.z_modules, -100, 100),
      OutOfRange((name + ".yaw_deg").c_str(), p.yaw_deg, -360, 360),
  });
}

// The scene's poses: in range, blocks above the ground, ahead of the
// creature and apart, slots apart. where: how the config names them
// ("task.build.", or the generator's).
std::string SceneError(const BuildSpec& b, const BuildScene& scene, const std::string& where) {
  const double size = b.block_size_modules;
  for (const char* what : {"blocks", "slots"}) {
    const std::vector<BlockPose>& poses = what[0] == 'b' ? scene.blocks : scene.slots;
    for (size_t i = 0; i < poses.size(); ++i) {
      const std::string name = fmt::format("{}{}[{}]", where, what, i);
      if (std::string error = PoseError(name, poses[i]); !error.empty())
        return error;
      if (poses[i].z_modules < 0)
        return fmt::format("{}.z_modules = {} is below the ground (z = 0)", name,
                           poses[i].z_modules);
      if (what[0] == 'b') {
        double front = std::numeric_limits<double>::infinity();
        for (const auto& corner : Footprint(poses[i], size))
          front = std::min(front, corner[1]);
        if (front < -kOverlapSlack) {
          return fmt::format(
              "{} reaches y = {:.3f}, behind the creature's front (y = 0): blocks start ahead of "
              "it, where no creature can stand inside them",
              name, front);
        }
      }
      for (size_t j = 0; j < i; ++j) {
        if (Overlap(poses[i], poses[j], size))
          return fmt::format("{} overlaps {}[{}] (blocks of {} modules)", name, what, j, size);
      }
    }
  }
  for (size_t i = 0; i < scene.blocks.size(); ++i) {
    for (size_t j = 0; j < scene.slots.size(); ++j) {
      if (Overlap(scene.blocks[i], scene.slots[j], size)) {
        return fmt::format(
            "{}blocks[{}] starts on slots[{}]: a block must be carried to its slot, not stand on "
            "it",
            where, i, j);
      }
    }
  }
  return "";
}

std::string Error(const TaskChoice& task) {
  const BuildSpec& b = task.Get<BuildSpec>();
  std::string error = FirstError({
      OutOfRange("task.build.block_size_modules", b.block_size_modules, 0.25, 4),
      Positive("task.build.block_mass_kg", b.block_mass_kg, 100),
      OutOfRange("task.build.block_friction", b.block_friction, 0, 10),
      OutOfRange("task.build.count", b.count, 1, kMostBlocks),
      OutOfRange("task.build.distance_modules", b.distance_modules, 0.5, 50),
      OutOfRange("task.build.spacing_modules", b.spacing_modules, 1, 10),
      OutOfRange("task.build.side_modules", b.side_modules, 1, 50),
      OutOfRange("task.build.scatter_modules", b.scatter_modules, 0, 2),
      Positive("task.build.place_tolerance_modules", b.place_tolerance_modules, 0.5),
      Positive("task.build.place_tolerance_deg", b.place_tolerance_deg, 45),
  });
  if (!error.empty())
    return error;
  if (b.layout != StructureLayout::kRow && b.layout != StructureLayout::kStack)
    return fmt::format("task.build.layout = {} is not ROW or STACK", static_cast<int>(b.layout));
  if (b.blocks.empty() != b.slots.empty()) {
    return fmt::format(
        "task.build lists {} blocks and {} slots: list both, or neither for the generator's",
        b.blocks.size(), b.slots.size());
  }
  if (b.blocks.size() > kMostBlocks)
    return fmt::format("task.build.blocks has {} blocks, at most {}", b.blocks.size(), kMostBlocks);
  if (b.slots.size() > b.blocks.size()) {
    return fmt::format("task.build.slots has {} slots but blocks only {}: each slot needs a block",
                       b.slots.size(), b.blocks.size());
  }
  const BuildScene scene = MakeBuildScene(b);
  error = SceneError(b, scene,
                     b.blocks.empty()
                         ? fmt::format("the generator's (task.build.count, distance_modules, "
                                       "spacing_modules, scatter_modules, seed = {}) ",
                                       b.seed)
                         : "task.build.");
  if (!error.empty())
    return error;
  error = StagesError("task.build", BuildSpec::kKind, b.stages,
                      {kReachBlock, kLatchBlock, kBringBlock, kReleaseBlock});
  if (!error.empty())
    return error;
  const auto releases = std::count_if(b.stages.begin(), b.stages.end(), [](const StageSpec& s) {
    return s.kind == kReleaseBlock;
  });
  if (releases > static_cast<long>(scene.slots.size())) {
    return fmt::format(
        "task.build.stages has {} {} stages, but the scene has {} slots: each places one block",
        releases, kReleaseBlock, scene.slots.size());
  }
  return "";
}

BlockPose PoseFromProto(const v1::BlockPose& m) {
  return {m.x_modules(), m.y_modules(), m.z_modules(), m.yaw_deg()};
}

void PoseToProto(const BlockPose& p, v1::BlockPose* m) {
  m->set_x_modules(p.x_modules);
  m->set_y_modules(p.y_modules);
  m->set_z_modules(p.z_modules);
  m->set_yaw_deg(p.yaw_deg);
}

TaskChoice FromProto(const google::protobuf::Message& message) {
  const auto& m = static_cast<const v1::BuildSpec&>(message);
  BuildSpec b;
  b.block_size_modules = m.block_size_modules();
  b.block_mass_kg = m.block_mass_kg();
  b.block_friction = m.block_friction();
  for (const v1::BlockPose& p : m.blocks())
    b.blocks.push_back(PoseFromProto(p));
  for (const v1::BlockPose& p : m.slots())
    b.slots.push_back(PoseFromProto(p));
  b.count = ToInt(m.count());
  b.distance_modules = m.distance_modules();
  b.spacing_modules = m.spacing_modules();
  b.side_modules = m.side_modules();
  b.layout = static_cast<StructureLayout>(static_cast<int>(m.layout()));
  b.scatter_modules = m.scatter_modules();
  b.seed = m.seed();
  b.place_tolerance_modules = m.place_tolerance_modules();
  b.place_tolerance_deg = m.place_tolerance_deg();
  b.stages = StagesFromProto(m.stages());
  return TaskChoice::Of(b);
}

void ToProto(const TaskChoice& task, google::protobuf::Message* message) {
  const BuildSpec& b = task.Get<BuildSpec>();
  auto* m = static_cast<v1::BuildSpec*>(message);
  m->set_block_size_modules(b.block_size_modules);
  m->set_block_mass_kg(b.block_mass_kg);
  m->set_block_friction(b.block_friction);
  for (const BlockPose& p : b.blocks)
    PoseToProto(p, m->add_blocks());
  for (const BlockPose& p : b.slots)
    PoseToProto(p, m->add_slots());
  m->set_count(static_cast<uint32_t>(b.count));
  m->set_distance_modules(b.distance_modules);
  m->set_spacing_modules(b.spacing_modules);
  m->set_side_modules(b.side_modules);
  m->set_layout(static_cast<v1::StructureLayout>(static_cast<int>(b.layout)));
  m->set_scatter_modules(b.scatter_modules);
  m->set_seed(b.seed);
  m->set_place_tolerance_modules(b.place_tolerance_modules);
  m->set_place_tolerance_deg(b.place_tolerance_deg);
  StagesToProto(b.stages, m->mutable_stages());
}

const bool kRegistered = RegisterTaskKind({
    .name = BuildSpec::kKind,
    .defaults =
        [] {
          return TaskChoice::Of(BuildSpec{});
        },
    .error = Error,
    .needs_connectors = true,
    .from_proto = FromProto,
    .to_proto = ToProto,
});

}  // namespace

BuildScene MakeBuildScene(const BuildSpec& spec) {
  if (!spec.blocks.empty())
    return {spec.blocks, spec.slots};
  BuildScene scene;
  Rng rng(spec.seed);
  const double last = (spec.count - 1) * spec.spacing_modules / 2;  // the row's last block, x
  for (int k = 0; k < spec.count; ++k) {
    BlockPose block{k * spec.spacing_modules - last, spec.distance_modules, 0, 0};
    if (spec.scatter_modules > 0) {
      block.x_modules += (2 * rng.UniformReal() - 1) * spec.scatter_modules;
      block.y_modules += (2 * rng.UniformReal() - 1) * spec.scatter_modules;
    }
    scene.blocks.push_back(block);
    BlockPose slot{last + spec.side_modules, spec.distance_modules, 0, 0};
    if (spec.layout == StructureLayout::kRow)
      slot.y_modules += k * spec.block_size_modules;
    else
      slot.z_modules = k * spec.block_size_modules;
    scene.slots.push_back(slot);
  }
  return scene;
}

std::vector<StageSpec> BuildStages(const BuildSpec& spec) {
  if (!spec.stages.empty())
    return spec.stages;
  std::vector<StageSpec> stages;
  for (size_t k = 0; k < MakeBuildScene(spec).slots.size(); ++k) {
    stages.push_back({kReachBlock, 1, 0.1});
    stages.push_back({kLatchBlock, 1, 1});
    stages.push_back({kBringBlock, 1, spec.place_tolerance_modules});
    stages.push_back({kReleaseBlock, 1, 1});
  }
  return stages;
}

}  // namespace molecube
