// The mechanical structure of a creature, independent of the physics
// engine: its parts (molecube halves and passive cubes), the rigid groups
// they weld into, and the revolute joints between the groups. A creature of
// m molecubes has m + 1 groups joined by m joints, a tree. Immutable.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "common/genome.h"
#include "common/lattice.h"
#include "common/sim_config.h"
#include "worker/sim/molecube_shape.h"

namespace molecube::sim {

enum class PartKind { kMinusHalf, kPlusHalf, kPassiveCube };

struct Part {
  int module = 0;
  PartKind kind = PartKind::kPassiveCube;
  int group = 0;
  Eigen::Vector3d module_centre;  // world position at assembly (m)
  MassProperties mass;            // centroid and inertia in world axes at assembly
  // The module's lattice axes in the world at assembly: the identity, but
  // for a creature a scene turns (scene_layout.h). Its shape's vertices
  // (molecube_shape.h, in lattice axes) sit at module_centre + axes * v.
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
};

struct Joint {
  int module = 0;          // the molecube
  int plus_group = 0;      // the group that holds its "+" half
  int minus_group = 0;     // the group that holds its "-" half
  Eigen::Vector3d anchor;  // module centre, world, at assembly
  Eigen::Vector3d axis;    // unit, world, from the "-" half towards the "+" half
};

// A free face of a module (no parent or child on it): a connector
// (SimConfig::connectors, docs/reconfiguration.md).
struct FreeFace {
  int module = 0;
  int face = 0;            // common/lattice.h's Face
  int group = 0;           // the rigid group of the part that carries it
  Eigen::Vector3d centre;  // world, at assembly
  Eigen::Vector3d normal;  // unit, outward, world, at assembly
  bool latches = false;    // a molecube's face latches; a passive cube's is latched onto
};

// One creature of a scene (scene_layout.h): its modules, joints and groups
// are these consecutive ranges of the layout's.
struct CreatureRange {
  int first_module = 0, module_count = 0;
  int first_joint = 0, joint_count = 0;
  int first_group = 0, group_count = 0;
  bool HasModule(int module) const {
    return module >= first_module && module < first_module + module_count;
  }
};

struct CreatureLayout {
  std::vector<Part> parts;
  std::vector<std::vector<int>> parts_of_module;  // 1 (passive) or 2 (minus, plus)
  std::vector<int> orientation_of_module;         // the genome's, 0 for passive modules
  int group_count = 0;
  std::vector<Joint> joints;  // one per molecube, in module order
  // The tree of groups rooted at group 0 (which holds part 0): each group's
  // parent group and the joint that links them (-1 for the root), in an
  // order where a parent comes before its children.
  std::vector<int> group_parent;
  std::vector<int> group_parent_joint;
  std::vector<int> group_order;
  // Pairs of modules that never collide with each other: the two halves of
  // one module, and a module and its parent (docs/model.md: directly joined).
  std::vector<std::vector<bool>> joined;
  // Every module's free faces, by module then face.
  std::vector<FreeFace> free_faces;
  // The scene's creatures, in order (one for a lone creature): a task's
  // scene of several (Task::SceneGenomes) numbers each one's modules,
  // parts, groups and joints after those of the creatures before it.
  std::vector<CreatureRange> creatures;
};

// The creature (index into layout.creatures) that holds the module.
int CreatureOfModule(const CreatureLayout& layout, int module);

// Places the creature so that its lowest face is `lift` above z = 0,
// centred on the origin in x and y. Precondition: CheckGenome is OK.
CreatureLayout BuildLayout(const Genome& genome, const SimConfig& config, double lift);

}  // namespace molecube::sim
