#include "worker/sim/export/export_model.h"

#include <algorithm>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "common/controller.h"
#include "common/input_error.h"
#include "worker/sim/episode.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/molecube_shape.h"
#include "worker/sim/replay/scene.h"
#include "worker/sim/simulator.h"
#include "worker/sim/world_settings.h"

namespace molecube::sim {

namespace {

std::array<double, 4> Rgba(const replay::Rgb& rgb) {
  return {rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0, 1.0};
}

// The mesh of a half of this orientation, added to the model's on first use.
int HalfMesh(int orientation, Half half, double size, ExportModel* model,
             std::map<std::pair<int, Half>, int>* mesh_of) {
  const auto [found, is_new] = mesh_of->try_emplace({orientation, half}, 0);
  if (!is_new)
    return found->second;
  replay::PartMesh hull;
  replay::BuildHull(HalfVertices(orientation, half, size), &hull);
  ExportMesh mesh;
  mesh.name = fmt::format("half_o{}_{}", orientation, half == Half::kPlus ? "plus" : "minus");
  for (const replay::Triangle& t : hull.triangles)
    mesh.triangles.push_back(t.corners);
  model->meshes.push_back(std::move(mesh));
  found->second = static_cast<int>(model->meshes.size()) - 1;
  return found->second;
}

}  // namespace

ExportModel BuildExportModel(const Genome& genome, const SimConfig& config,
                             const std::string& name) {
  if (const std::string why = WhyNotEvaluable(genome, config, 0, /*driven=*/true); !why.empty())
    throw InputError("cannot export the creature: " + why);
  const PreparedCreature prepared = Prepare(genome, config, 0);
  if (prepared.layout.creatures.size() > 1) {
    throw InputError(fmt::format(
        "cannot export the scene of task {}: it holds {} creatures, whose robot forms by welds "
        "during the motion; export the creature under a task of one creature (LOCOMOTION)",
        config.task.kind(), prepared.layout.creatures.size()));
  }
  ExportModel model = ModelOfLayout(prepared.layout, config, name);
  model.genome = genome;
  return model;
}

ExportModel ModelOfLayout(const CreatureLayout& layout, const SimConfig& config,
                          const std::string& name) {
  const CreatureBodies bodies = BuildCreatureBodies(layout, config);

  ExportModel model;
  model.name = name;
  model.config = config;
  model.friction = config.friction;
  model.restitution = config.restitution;
  model.gravity = GravityVector(config);
  model.stall_torque_nm = config.motor_max_torque_nm;
  model.velocity_limit_rad_s =
      config.motor.model == MotorModel::kDcServo
          ? config.motor.no_load_speed_rad_s
          : GenesOf(config.controller).MaxTargetVelocity(config.controller);

  // Links in the tree's order (a parent before its children), each framed
  // at the joint to its parent.
  std::vector<int> link_of_group(static_cast<size_t>(layout.group_count), -1);
  for (const int group : layout.group_order) {
    ExportLink link;
    link.group = group;
    const int parent_joint = layout.group_parent_joint[static_cast<size_t>(group)];
    link.name = parent_joint < 0 ? "base" : fmt::format("link_{}", group);
    link.origin = parent_joint < 0 ? layout.parts.front().module_centre
                                   : layout.joints[static_cast<size_t>(parent_joint)].anchor;
    const GroupBody& body = bodies.groups[static_cast<size_t>(group)];
    link.mass = body.mass;
    link.com = body.frame.translation() - link.origin;
    link.inertia =
        body.frame.linear() * body.principal_inertia.asDiagonal() * body.frame.linear().transpose();
    link_of_group[static_cast<size_t>(group)] = static_cast<int>(model.links.size());
    model.links.push_back(std::move(link));
  }
  for (const int group : layout.group_order) {
    const int j = layout.group_parent_joint[static_cast<size_t>(group)];
    if (j < 0)
      continue;
    const Joint& joint = layout.joints[static_cast<size_t>(j)];
    ExportJoint out;
    out.module = joint.module;
    out.name = fmt::format("m{}", joint.module);
    out.parent_link = link_of_group[static_cast<size_t>(layout.group_parent[group])];
    out.child_link = link_of_group[static_cast<size_t>(group)];
    out.origin = model.links[static_cast<size_t>(out.child_link)].origin -
                 model.links[static_cast<size_t>(out.parent_link)].origin;
    out.child_holds_plus = joint.plus_group == group;
    out.axis = out.child_holds_plus ? Eigen::Vector3d(-joint.axis) : joint.axis;
    model.links[static_cast<size_t>(out.child_link)].parent_joint =
        static_cast<int>(model.joints.size());
    model.joints.push_back(out);
  }

  // Each part's exact shape (the simulator's hull is this, shrunk by the
  // collision margin and rounded by it again: the same faces, rounded edges).
  std::map<std::pair<int, Half>, int> mesh_of;
  std::vector<std::string> part_names;  // by part, its geometry's
  model.clearance_m = std::numeric_limits<double>::infinity();
  for (const Part& part : layout.parts) {
    model.clearance_m =
        std::min(model.clearance_m, part.module_centre.z() - config.module_size_m / 2);
    ExportLink& link = model.links[static_cast<size_t>(link_of_group[part.group])];
    ExportGeometry geometry;
    geometry.pose.linear() = part.axes;
    geometry.pose.translation() = part.module_centre - link.origin;
    if (part.kind == PartKind::kPassiveCube) {
      geometry.name = fmt::format("m{}_cube", part.module);
      geometry.box_edge = config.module_size_m;
      geometry.rgba = Rgba(replay::kPassiveColour);
    } else {
      const Half half = part.kind == PartKind::kPlusHalf ? Half::kPlus : Half::kMinus;
      geometry.name = fmt::format("m{}_{}", part.module, half == Half::kPlus ? "plus" : "minus");
      geometry.mesh = HalfMesh(layout.orientation_of_module[static_cast<size_t>(part.module)], half,
                               config.module_size_m, &model, &mesh_of);
      geometry.rgba =
          Rgba(half == Half::kPlus ? replay::kPlusHalfColour : replay::kMinusHalfColour);
    }
    part_names.push_back(geometry.name);
    link.geometries.push_back(std::move(geometry));
  }

  // The links of directly joined modules (two halves of one molecube, a
  // module and its parent) never collide, as in the simulator; every other
  // pair of parts in different groups does, when self_collision is on.
  std::map<std::pair<int, int>, bool> excluded;
  for (size_t a = 0; a < layout.parts.size(); ++a) {
    for (size_t b = a + 1; b < layout.parts.size(); ++b) {
      const Part& pa = layout.parts[a];
      const Part& pb = layout.parts[b];
      if (pa.group == pb.group)
        continue;
      if (layout.joined[static_cast<size_t>(pa.module)][static_cast<size_t>(pb.module)]) {
        const int la = link_of_group[pa.group], lb = link_of_group[pb.group];
        excluded[{std::min(la, lb), std::max(la, lb)}] = true;
      } else if (config.self_collision) {
        model.colliding_parts.emplace_back(part_names[a], part_names[b]);
      }
    }
  }
  for (const auto& [pair, unused] : excluded)
    model.excluded_pairs.push_back(pair);
  return model;
}

}  // namespace molecube::sim
