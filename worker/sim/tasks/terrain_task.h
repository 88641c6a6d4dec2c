// TERRAIN (locomotion over uneven ground: RoboGen's rough terrain,
// Revolve2's rugged one, EvoGym's stairs; the paper's stair climbing):
// paper eq. 2 over a seeded heightfield (ROUGH) or up a staircase (STEPS,
// worker/sim/terrain.h), plus, on STEPS, the height the centre of mass
// gained over the motion phase (module units). Metrics: dx_modules,
// dy_modules, dz_modules.
#pragma once

#include <memory>

#include "common/tasks/terrain_spec.h"
#include "worker/sim/task.h"

namespace molecube::sim {

// The task's ground for a creature as assembled (the staircase starts ahead
// of its bounding box).
std::shared_ptr<const GroundSurface> MakeTerrain(const TerrainSpec& spec,
                                                 const CreatureLayout& layout,
                                                 double module_size_m);
// The fitness of a centre of mass that went from start to end (world, m).
double TerrainFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                      const SimConfig& config);

}  // namespace molecube::sim
