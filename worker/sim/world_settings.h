// Settings every representation's Bullet world shares: gravity, solver
// iterations, contact generation, the ground, and the joint frame.
#pragma once

#include <memory>

#include <btBulletDynamicsCommon.h>

#include <Eigen/Geometry>

#include "common/sim_config.h"
#include "worker/sim/creature_layout.h"

namespace molecube::sim {

void ConfigureWorld(const SimConfig& config, btDefaultCollisionConfiguration* collision,
                    btDynamicsWorld* world);

// The static ground plane z = 0 with the config's friction.
std::unique_ptr<btRigidBody> MakeGround(const SimConfig& config, btStaticPlaneShape* shape);

// The joint's frame in the world at assembly: origin at the module centre,
// z along the axis (from the "-" towards the "+" half).
Eigen::Isometry3d JointFrame(const Joint& joint);

}  // namespace molecube::sim
