// PUSH (object displacement: the paper's "block pushing", EvoGym's Pusher):
// once the creature has settled, a passive box of the configured size,
// mass and friction is placed gap_modules ahead (+y) of the creature's
// bounding box, centred on it in x, resting on the ground. Fitness: the
// box's displacement along +y minus lateral_weight times its drift along x,
// in module units (paper eq. 2, applied to the box). Metrics:
// box_dx_modules, box_dy_modules, and the creature's dx_modules, dy_modules.
// The box's contacts, with the ground and with the creature, have
// box_friction in force, as the creature's have the config's friction.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "common/tasks/push_spec.h"
#include "worker/sim/task.h"

namespace molecube::sim {

// Where the box goes for the creature as it is now in `world`.
BoxBody PlaceBox(const CreatureLayout& layout, const CreatureWorld& world, const SimConfig& config);
// The middle of the creature's front as it is now in `world`: the front
// face (+y) of its parts' bounding box, centred on it in x, at z = 0.
Eigen::Vector3d CreatureFront(const CreatureLayout& layout, const CreatureWorld& world,
                              double module_size_m);
// The distance (m) from a point to a box of this size in this state: 0 on
// or inside it, however the box has turned.
double DistanceToBox(const Eigen::Vector3d& point, const GroupState& box,
                     const Eigen::Vector3d& size);
// The distance (m) from the nearest corner of the creature's parts to the
// box: 0 once a corner touches it.
double CreatureToBox(const CreatureLayout& layout, const CreatureWorld& world,
                     const GroupState& box, const Eigen::Vector3d& size, double module_size_m);
// "" while a task's box is sane, else why the run is UNSTABLE, naming it
// (`what`: "the box").
std::string BoxError(const GroupState& box, const SimConfig& config, std::string_view what);
// The fitness of a box that moved from start to end (world, m).
double PushFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                   const SimConfig& config);

}  // namespace molecube::sim
