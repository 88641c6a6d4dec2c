#include "worker/sim/replay/upright_frame.h"

#include "common/trials.h"
#include "worker/sim/bullet_eigen.h"
#include "worker/sim/world_settings.h"

namespace molecube::replay {

Eigen::Isometry3d UprightFromWorld(const SimConfig& config, const Eigen::Vector3d& pivot) {
  // The picture turns the whole world, ground, creature, boxes, marker and
  // terrain alike, rather than tilting the ground alone: a rigid turn keeps
  // every contact and distance the simulation had, and only a frame in
  // which gravity is vertical shows which way is uphill. Derived from the
  // very gravity vector the simulator applies, so the two cannot drift.
  const Eigen::Vector3d gravity = sim::ToEigen(sim::Gravity(config));
  Eigen::Isometry3d upright = Eigen::Isometry3d::Identity();
  if (gravity.squaredNorm() == 0)
    return upright;  // no gravity: no down to turn towards
  upright.linear() =
      Eigen::Quaterniond::FromTwoVectors(gravity, -Eigen::Vector3d::UnitZ()).toRotationMatrix();
  upright.translation() = pivot - upright.linear() * pivot;
  return upright;
}

Eigen::Isometry3d UprightFromWorld(const Recording& recording) {
  const SimConfig trial_config =
      TrialConfig(recording.config, DrawTrial(recording.config, recording.trial));
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  if (!recording.frames.empty())
    pivot.head<2>() = recording.frames.front().com.head<2>();
  return UprightFromWorld(trial_config, pivot);
}

}  // namespace molecube::replay
