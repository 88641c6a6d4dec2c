#include "worker/sim/scene_layout.h"

#include <algorithm>

#include "common/check.h"
#include "worker/sim/group_bodies.h"

namespace molecube::sim {

namespace {

// An index of the creature's own numbering in the scene's: -1 stays -1.
int Shifted(int index, int offset) {
  return index < 0 ? index : index + offset;
}

// Appends one creature, moved by `pose`, to the scene.
void Append(const CreatureLayout& one, const Eigen::Isometry3d& pose, CreatureLayout* scene) {
  const Eigen::Matrix3d r = pose.linear();
  const int modules = static_cast<int>(scene->parts_of_module.size());
  const int parts = static_cast<int>(scene->parts.size());
  const int groups = scene->group_count;
  const int joints = static_cast<int>(scene->joints.size());
  MOLECUBE_CHECK(one.creatures.size() == 1, "a scene's creature is one creature, not {}",
                 one.creatures.size());
  for (Part part : one.parts) {
    part.module += modules;
    part.group += groups;
    part.module_centre = pose * part.module_centre;
    part.mass.centroid = pose * part.mass.centroid;
    part.mass.inertia = r * part.mass.inertia * r.transpose();
    part.axes = r * part.axes;
    scene->parts.push_back(part);
  }
  for (std::vector<int> of_module : one.parts_of_module) {
    for (int& p : of_module)
      p += parts;
    scene->parts_of_module.push_back(std::move(of_module));
  }
  scene->orientation_of_module.insert(scene->orientation_of_module.end(),
                                      one.orientation_of_module.begin(),
                                      one.orientation_of_module.end());
  for (Joint joint : one.joints) {
    joint.module += modules;
    joint.plus_group += groups;
    joint.minus_group += groups;
    joint.anchor = pose * joint.anchor;
    joint.axis = r * joint.axis;
    scene->joints.push_back(joint);
  }
  for (size_t g = 0; g < one.group_parent.size(); ++g) {
    scene->group_parent.push_back(Shifted(one.group_parent[g], groups));
    scene->group_parent_joint.push_back(Shifted(one.group_parent_joint[g], joints));
    scene->group_order.push_back(one.group_order[g] + groups);
  }
  for (FreeFace face : one.free_faces) {
    face.module += modules;
    face.group += groups;
    face.centre = pose * face.centre;
    face.normal = r * face.normal;
    scene->free_faces.push_back(face);
  }
  scene->group_count += one.group_count;
  scene->creatures.push_back({.first_module = modules,
                              .module_count = static_cast<int>(one.parts_of_module.size()),
                              .first_joint = joints,
                              .joint_count = static_cast<int>(one.joints.size()),
                              .first_group = groups,
                              .group_count = one.group_count});
}

}  // namespace

CreatureLayout CombineLayouts(const std::vector<CreatureLayout>& layouts,
                              const std::vector<Eigen::Isometry3d>& poses) {
  MOLECUBE_CHECK(layouts.size() == poses.size() && !layouts.empty(),
                 "{} layouts and {} poses for a scene", layouts.size(), poses.size());
  CreatureLayout scene;
  for (size_t c = 0; c < layouts.size(); ++c)
    Append(layouts[c], poses[c], &scene);
  // Joined within each creature only (block diagonal).
  const size_t n = scene.parts_of_module.size();
  scene.joined.assign(n, std::vector<bool>(n, false));
  for (size_t c = 0; c < layouts.size(); ++c) {
    const CreatureLayout& one = layouts[c];
    const auto first = static_cast<size_t>(scene.creatures[c].first_module);
    for (size_t i = 0; i < one.joined.size(); ++i) {
      for (size_t k = 0; k < one.joined[i].size(); ++k)
        scene.joined[first + i][first + k] = one.joined[i][k];
    }
  }
  return scene;
}

double FootprintRadius(const CreatureLayout& layout, double module_size_m) {
  double radius = 0;
  for (const Part& part : layout.parts) {
    const int orientation = layout.orientation_of_module[static_cast<size_t>(part.module)];
    for (const Eigen::Vector3d& v : ShrunkPartVertices(part.kind, orientation, module_size_m, 0.0))
      radius = std::max(radius, (part.module_centre + part.axes * v).head<2>().norm());
  }
  return radius;
}

}  // namespace molecube::sim
