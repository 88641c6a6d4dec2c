// BUILD (docs/reconfiguration.md, "Building"): the paper's goal of
// transforming an external structure, in its simplest form. Free blocks
// (cubes with connector faces) stand ahead of the creature; goal slots
// stand off its walking axis, so that walking forward or pushing cannot
// fill them. The creature must reach a block, latch it, bring it to its
// slot and let it go there, for each block in turn: a task of stages
// (worker/sim/stage_track.h), the settings' or BuildStages' default.
//
// The current block is chosen when a block's first stage begins: the
// blocks not yet placed are matched to the free slots by the least summed
// distance (slot_assignment.h), and of those whose slot has what it stands
// on (a stack goes up from the ground) the one nearest the creature is
// taken, with its slot. A block is placed when it lies on a slot within the
// placing tolerances (OnSlot), is welded no more (the robot must let go),
// and the weld that last held it let it go near the slot: carried there
// (pushed there, it does not count).
//
// Metrics: blocks_placed (slots filled at the end), mean_slot_distance_
// modules (each slot's block, by the least-sum matching, its distance at
// the end), blocks_held_at_end, welds_formed (captures of a block), the
// stages' and the creature's dx_modules, dy_modules.
#pragma once

#include <Eigen/Geometry>

#include "common/tasks/build_spec.h"
#include "worker/sim/task.h"

namespace molecube::sim {

// The least angle (rad) between two orientations of a cube: over its 24
// symmetries, as a cube turned by a quarter turn fills the same slot.
double CubeTurn(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// Whether a block of this pose (centre and axes, world) lies on the slot
// within the spec's tolerances. module_size_m scales them.
bool OnSlot(const Eigen::Isometry3d& block, const Eigen::Isometry3d& slot, const BuildSpec& spec,
            double module_size_m);

// A pose of BUILD's frame (module units; the bottom face's height) as the
// block's centre and axes in the world, for a creature whose front
// (CreatureFront) is `front`.
Eigen::Isometry3d BlockWorldPose(const Eigen::Vector3d& front, const BlockPose& pose,
                                 const BuildSpec& spec, double module_size_m);

}  // namespace molecube::sim
