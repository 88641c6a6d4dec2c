// A creature in a fresh Bullet world on the ground plane, built from its
// layout: the seam of a representation (today the rigid groups, one body per
// rigid group and a hinge per molecube). Owns every Bullet
// object of its world; one world per evaluation, used by one thread.
#pragma once

#include <memory>

#include <Eigen/Geometry>

#include "common/sim_config.h"
#include "worker/sim/connectors.h"
#include "worker/sim/creature_layout.h"
#include "worker/sim/ground_surface.h"

namespace molecube::sim {

struct GroupState {
  Eigen::Vector3d com;               // centre of mass, world (m)
  Eigen::Vector3d linear_velocity;   // m/s
  Eigen::Vector3d angular_velocity;  // rad/s, world axes
  Eigen::Isometry3d pose;            // group frame -> world; assembly-time world -> now
};

// A passive box a task adds to the world (PUSH's), resting where it is put.
struct BoxBody {
  Eigen::Vector3d size = Eigen::Vector3d::Ones();  // edge lengths along its x, y, z (m)
  double mass_kg = 1.0;
  double friction = 0.8;  // the coefficient in force at its contacts
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // its centre and axes, world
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
  // SimConfig::time_step_s: solver.substeps physics steps.
  virtual void Step() = 0;
  virtual GroupState Group(int group) const = 0;
  // Each rigid group's contact points with the ground (its ground
  // manifolds', ground_contacts.h) as the last step solved them, by group.
  virtual std::vector<int> GroundContactPoints() const = 0;
  // Adds a box in contact with the ground and the creature; returns its
  // index.
  virtual int AddBox(const BoxBody& box);
  virtual int BoxCount() const { return 0; }
  // The box's state (pose: its frame -> world) and edge lengths.
  virtual GroupState Box(int box) const;
  virtual Eigen::Vector3d BoxSize(int box) const;

  // Connectors (SimConfig::connectors, worker/sim/connectors.h), which only
  // the articulated world has; without them a latch does nothing and no
  // weld forms. The module's latch command, held until changed (a module
  // with no latching face ignores it).
  virtual void SetLatch(int module, bool on) {
    (void)module;
    (void)on;
  }
  // Every capture, release and break so far, in order.
  virtual const std::vector<WeldEvent>& WeldEvents() const;
  // The welds that hold now.
  virtual std::vector<WeldState> Welds() const { return {}; }
  // Every module's connector sensors now, by module (Connectors::Sense):
  // touching and latched, 1 or 0. Without connectors: empty.
  virtual void SenseConnectors(std::vector<uint8_t>* touching,
                               std::vector<uint8_t>* latched) const {
    touching->clear();
    latched->clear();
  }
};

// The creature's centre of mass (world, m).
Eigen::Vector3d CentreOfMass(const CreatureLayout& layout, const CreatureWorld& world);

// ground: the task's terrain (must outlive the world), or nullptr for the
// plane z = 0.
std::unique_ptr<CreatureWorld> BuildRigidGroupWorld(const CreatureLayout& layout,
                                                    const SimConfig& config,
                                                    const GroundSurface* ground = nullptr);
// The same creature in reduced coordinates (representations/articulated_world.cc).
std::unique_ptr<CreatureWorld> BuildArticulatedWorld(const CreatureLayout& layout,
                                                     const SimConfig& config,
                                                     const GroundSurface* ground = nullptr);
// The world of config.representation. Precondition: SimConfigError(config)
// is "" and the kind's world is registered (each kind of
// common/representations/ has its world in representations/).
std::unique_ptr<CreatureWorld> BuildWorld(const CreatureLayout& layout, const SimConfig& config,
                                          const GroundSurface* ground = nullptr);

using WorldFactory = std::unique_ptr<CreatureWorld> (*)(const CreatureLayout& layout,
                                                        const SimConfig& config,
                                                        const GroundSurface* ground);
// Adds (or replaces) the world of the representation kind of this name;
// returns true, for a registrar at namespace scope in the world's file,
// which worker/CMakeLists.txt links whole. Not thread-safe: before main.
bool RegisterWorld(const std::string& name, WorldFactory factory);

}  // namespace molecube::sim
