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

#include "common/tasks/push_spec.h"
#include "worker/sim/task.h"

namespace molecube::sim {

// Where the box goes for the creature as it is now in `world`.
BoxBody PlaceBox(const CreatureLayout& layout, const CreatureWorld& world, const SimConfig& config);
// The fitness of a box that moved from start to end (world, m).
double PushFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                   const SimConfig& config);

}  // namespace molecube::sim
