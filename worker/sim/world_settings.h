// Settings every representation's Bullet world shares: gravity, solver
// iterations, contact generation, the ground, and the joint frame.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <btBulletDynamicsCommon.h>

#include "common/sim_config.h"
#include "worker/sim/creature_layout.h"
#include "worker/sim/creature_world.h"

namespace molecube::sim {

// Contact points are kept while the surfaces are closer than this (m).
double ContactThreshold(const SimConfig& config);

// Gravity in the ground's frame (m/s^2): along -z, tilted by the ground's
// slope towards its azimuth; Gravity is the same in Bullet's scalars.
Eigen::Vector3d GravityVector(const SimConfig& config);
btVector3 Gravity(const SimConfig& config);

// The static ground plane z = 0. Bullet multiplies the friction of the two
// bodies in contact: the ground's is 1, so a contact that Bullet makes has
// the creature's, the config's, coefficient.
std::unique_ptr<btRigidBody> MakeGround(const SimConfig& config, btStaticPlaneShape* shape);

// A dispatcher that only hands out manifolds: a creature needs one per group
// and per candidate pair, so Bullet's default pools (4096 each, megabytes
// per world) are cut down; it allocates more when they are full.
btDefaultCollisionConstructionInfo SmallCollisionPools();

// A task's box as the collision hull both representations give it: its 8
// corners, each moved in by the collision margin (group_bodies.h) and
// rounded by it (put into *corners, box frame), with its polyhedral
// features ready for face clipping.
std::unique_ptr<btConvexHullShape> BoxHull(const BoxBody& box, double margin,
                                           std::vector<btVector3>* corners);
// A uniform box's principal inertia (kg m^2), along its edges.
Eigen::Vector3d BoxInertia(const BoxBody& box);

// The joint's frame in the world at assembly: origin at the module centre,
// z along the axis (from the "-" towards the "+" half).
Eigen::Isometry3d JointFrame(const Joint& joint);

}  // namespace molecube::sim
