// A scene of several creatures as one layout (Task::SceneGenomes): each
// creature's own layout turned and moved to where the task stands it, then
// numbered after the ones before it. The worlds, the contacts and the
// connectors see one layout of several trees; the simulator gives each
// creature its own controller over its own range (CreatureLayout::creatures).
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "worker/sim/creature_layout.h"

namespace molecube::sim {

// The layouts (each a lone creature's, as BuildLayout gives it) moved by
// their poses (one each, a rigid transform of the world) into one. No two
// creatures' modules are joined: they collide with each other whatever
// SimConfig::self_collision says.
CreatureLayout CombineLayouts(const std::vector<CreatureLayout>& layouts,
                              const std::vector<Eigen::Isometry3d>& poses);

// The radius (m) of the creature's footprint about the vertical axis
// through the world origin: the farthest horizontal reach of a part's
// corner, at assembly.
double FootprintRadius(const CreatureLayout& layout, double module_size_m);

}  // namespace molecube::sim
