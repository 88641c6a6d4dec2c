// LOCOMOTION: walk along +y. Paper eq. 2 (../../docs/model.md): forward
// progress of the centre of mass over the motion phase minus the weighted
// sideways deviation, in module units (worker/sim/fitness.h). Metrics:
// dx_modules and dy_modules, the centre of mass's displacement.
#pragma once

#include <memory>

#include "common/tasks/locomotion_spec.h"
#include "worker/sim/task.h"

namespace molecube::sim {

// The metrics of a displacement from start to end (world, m): dx_modules,
// dy_modules. TERRAIN and PUSH report the creature's too.
std::vector<Metric> DisplacementMetrics(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                                        double module_size_m, const char* prefix = "");

}  // namespace molecube::sim
