#include "worker/sim/world_settings.h"

#include "worker/sim/bullet_eigen.h"

namespace molecube::sim {

double ContactThreshold(const SimConfig& config) { return 0.02 * config.module_size_m; }

void ConfigureSolver(const SimConfig& config, btContactSolverInfo* solver) {
  solver->m_numIterations = config.solver_iterations;
  // Split impulse acts only past a penetration of 4 cm (a meter-scale
  // default): on 10 cm modules it never fires and costs only bookkeeping.
  solver->m_splitImpulse = false;
}

void ConfigureWorld(const SimConfig& config, btDynamicsWorld* world) {
  world->setGravity(btVector3(0, 0, static_cast<btScalar>(-config.gravity_m_s2)));
  ConfigureSolver(config, &world->getSolverInfo());
}

std::unique_ptr<btRigidBody> MakeGround(const SimConfig& config, btStaticPlaneShape* shape) {
  btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape);
  info.m_friction = static_cast<btScalar>(config.friction);
  info.m_restitution = static_cast<btScalar>(config.restitution);
  return std::make_unique<btRigidBody>(info);
}

Eigen::Isometry3d JointFrame(const Joint& joint) {
  const Eigen::Vector3d z = joint.axis.normalized();
  // Any x perpendicular to z; the hinge only uses z and the zero angle.
  const Eigen::Vector3d helper =
      std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = (helper - helper.dot(z) * z).normalized();
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear().col(0) = x;
  frame.linear().col(1) = z.cross(x);
  frame.linear().col(2) = z;
  frame.translation() = joint.anchor;
  return frame;
}

}  // namespace molecube::sim
