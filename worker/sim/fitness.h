// The fitness of the locomotion task (paper eq. 2, as docs/model.md reads it):
// forward progress along +y minus the weighted sideways deviation, of the
// centre of mass, in module units. LOCOMOTION's score
// (worker/sim/tasks/locomotion_task.h), and the base of PUSH's (applied to
// the box) and TERRAIN's. The tasks themselves: worker/sim/task.h.
#pragma once

#include <Eigen/Core>

#include "common/sim_config.h"

namespace molecube::sim {

// start: centre of mass at the end of the rest phase; end: at the end of
// the motion phase (world, m).
double LocomotionFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                         const SimConfig& config);

}  // namespace molecube::sim
