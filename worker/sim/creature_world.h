// A creature in a fresh Bullet world on the ground plane, built from its
// layout, in one of the representations of SimConfig. Owns every Bullet
// object of its world; one world per evaluation, used by one thread.
#pragma once

#include <memory>

#include <Eigen/Geometry>

#include "common/sim_config.h"
#include "worker/sim/creature_layout.h"

namespace molecube::sim {

struct GroupState {
  Eigen::Vector3d com;               // centre of mass, world (m)
  Eigen::Vector3d linear_velocity;   // m/s
  Eigen::Vector3d angular_velocity;  // rad/s, world axes
  Eigen::Isometry3d pose;            // group frame -> world; assembly-time world -> now
};

class CreatureWorld {
 public:
  virtual ~CreatureWorld() = default;
  // The motor of joint j drives the "+" half relative to the "-" half about
  // the joint axis at `velocity` rad/s, within the torque limit.
  virtual void SetMotorTarget(int joint, double velocity) = 0;
  // The angle (rad) of the "+" half relative to the "-" half, 0 at assembly.
  virtual double JointAngle(int joint) const = 0;
  // The rate of JointAngle (rad/s), from the bodies' velocities.
  virtual double JointVelocity(int joint) const = 0;
  // One physics step of SimConfig::time_step_s.
  virtual void Step() = 0;
  virtual GroupState Group(int group) const = 0;
};

std::unique_ptr<CreatureWorld> BuildRigidGroupWorld(const CreatureLayout& layout,
                                                    const SimConfig& config);
std::unique_ptr<CreatureWorld> BuildMultiBodyWorld(const CreatureLayout& layout,
                                                   const SimConfig& config);

}  // namespace molecube::sim
