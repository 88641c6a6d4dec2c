// TARGET (targeted locomotion, as ARIEL's and RoboGen's "chasing" task):
// walk to a target point distance_modules from where the creature settled,
// at bearing bearings_deg[trial % n] from +y towards +x, so that a run with
// one trial per bearing rewards steering, not walking straight. Fitness:
// the distance closed, in module units (distance_modules at the target,
// negative when the creature walked away). Metrics: final_distance_modules,
// bearing_deg, and the centre of mass's dx_modules, dy_modules. The task
// sensors give each molecube the cosine and sine of the target's bearing
// from the module's forward axis (its "-" half's y axis, on the ground).
#pragma once

#include <array>
#include <memory>

#include "common/tasks/target_spec.h"
#include "worker/sim/task.h"

namespace molecube::sim {

// The task sensors of TARGET, for any task that steers to a point: the
// cosine and sine of the bearing of `target` (world) from the joint's
// module's forward axis (its "-" half's y axis, on the ground; its x axis
// if y stands up), turning from +x towards +y; zeros on top of it.
std::array<double, 2> BearingSense(const CreatureLayout& layout, const CreatureWorld& world,
                                   int joint, const Eigen::Vector3d& target);
// The way from `from` to `to` (world, horizontal), in the joint's module's
// heading frame as BearingSense's: the cosine and sine of its bearing from
// the module's forward axis, times min(1, its length / fade_m). A unit
// bearing while far; it falls to zeros on arrival, so that a controller
// can tell it has got there (BUILD's block to its slot).
std::array<double, 2> ArrivalSense(const CreatureLayout& layout, const CreatureWorld& world,
                                   int joint, const Eigen::Vector3d& from,
                                   const Eigen::Vector3d& to, double fade_m);
// The target of trial `trial` for a creature that settled at `start`
// (world, m; on the ground plane of start).
Eigen::Vector3d TargetPoint(const Eigen::Vector3d& start, const TargetSpec& spec, int trial,
                            double module_size_m);
// The distance closed (module units) from start to end, horizontally.
double TargetFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& target,
                     const Eigen::Vector3d& end, double module_size_m);

}  // namespace molecube::sim
