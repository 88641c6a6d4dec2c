// The frame both viewers draw a replay in: the simulation's world turned so
// that its gravity points straight down. The simulator keeps the ground at
// z = 0 and tilts gravity instead (worker/sim/world_settings.h), so drawn in
// its own frame a tilted trial looks like a creature sliding on flat ground;
// drawn upright, the ground is the slope it climbs. Pure functions.
#pragma once

#include <Eigen/Geometry>

#include "common/sim_config.h"
#include "worker/sim/replay/recording.h"

namespace molecube::replay {

// The rigid turn of the simulation's world that takes the gravity the
// simulator uses under `config` (a trial's: TrialConfig) to -z, about
// `pivot` (world, m), which stays where it is. The turn is the smallest
// one, so the ground's downhill direction keeps its azimuth. The identity
// on flat ground.
Eigen::Isometry3d UprightFromWorld(const SimConfig& config, const Eigen::Vector3d& pivot);

// The recording's trial's upright frame, about the ground point under the
// creature's first centre of mass: what molecube-view and the replay JSON
// (hence the dashboard) both draw with.
Eigen::Isometry3d UprightFromWorld(const Recording& recording);

}  // namespace molecube::replay
