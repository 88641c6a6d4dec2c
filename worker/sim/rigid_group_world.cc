// CreatureWorld as one btRigidBody per rigid group (a compound of hulls)
// joined by motorized hinge constraints: the representation measured
// fastest here (docs/simulation.md).
#include <btBulletDynamicsCommon.h>

#include <memory>
#include <vector>

#include "worker/sim/bullet_eigen.h"
#include "worker/sim/collision_filter.h"
#include "worker/sim/creature_world.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/world_settings.h"

namespace molecube::sim {

namespace {

class RigidGroupWorld final : public CreatureWorld {
 public:
  RigidGroupWorld(const CreatureLayout& layout, const SimConfig& config)
      : config_(config),
        filter_(layout.joined, config.self_collision),
        dispatcher_(&collision_config_),
        world_(&dispatcher_, &broadphase_, &solver_, &collision_config_) {
    InstallCollisionCallbacks();
    ConfigureWorld(config, &collision_config_, &world_);
    ground_ = MakeGround(config, &ground_shape_);
    world_.addRigidBody(ground_.get());

    groups_ = BuildGroupBodies(layout, config, filter_);
    for (GroupBody& group : groups_) {
      btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(group.mass), nullptr,
                                                    group.shape.get(),
                                                    ToBullet(Eigen::Vector3d(group.principal_inertia)));
      info.m_startWorldTransform = ToBullet(group.frame);
      info.m_friction = static_cast<btScalar>(config.friction);
      info.m_restitution = static_cast<btScalar>(config.restitution);
      auto body = std::make_unique<btRigidBody>(info);
      // A motor target change does not wake a sleeping body: never sleep.
      body->setActivationState(DISABLE_DEACTIVATION);
      world_.addRigidBody(body.get());
      bodies_.push_back(std::move(body));
    }
    const btScalar max_impulse =
        static_cast<btScalar>(config.motor_max_torque_nm * config.time_step_s);
    for (const Joint& joint : layout.joints) {
      const Eigen::Isometry3d frame = JointFrame(joint);
      btRigidBody& plus = *bodies_[joint.plus_group];
      btRigidBody& minus = *bodies_[joint.minus_group];
      auto hinge = std::make_unique<btHingeConstraint>(
          plus, minus, ToBullet(groups_[joint.plus_group].frame.inverse() * frame),
          ToBullet(groups_[joint.minus_group].frame.inverse() * frame),
          /*useReferenceFrameA=*/false);
      hinge->enableAngularMotor(true, 0, max_impulse);
      // Collisions between the two groups stay on: the filter drops only
      // the pairs of directly joined modules.
      world_.addConstraint(hinge.get(), /*disableCollisionsBetweenLinkedBodies=*/false);
      hinges_.push_back(std::move(hinge));
    }
  }

  ~RigidGroupWorld() override {
    for (auto& hinge : hinges_) world_.removeConstraint(hinge.get());
    for (auto& body : bodies_) world_.removeRigidBody(body.get());
    world_.removeRigidBody(ground_.get());
  }

  void SetMotorTarget(int joint, double velocity) override {
    // Bullet drives the velocity of body A (the "+" group) relative to B
    // about the frame's z; its angle has the opposite sign convention.
    hinges_[joint]->setMotorTargetVelocity(static_cast<btScalar>(-velocity));
  }

  double JointAngle(int joint) const override { return -hinges_[joint]->getHingeAngle(); }

  void Step() override {
    world_.stepSimulation(static_cast<btScalar>(config_.time_step_s), 0,
                          static_cast<btScalar>(config_.time_step_s));
  }

  GroupState Group(int group) const override {
    const btRigidBody& body = *bodies_[group];
    const Eigen::Isometry3d pose = ToEigen(body.getCenterOfMassTransform());
    return {ToEigen(body.getCenterOfMassPosition()), ToEigen(body.getLinearVelocity()),
            pose * groups_[group].frame.inverse()};
  }

 private:
  SimConfig config_;
  CollisionFilter filter_;
  btDefaultCollisionConfiguration collision_config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
  btStaticPlaneShape ground_shape_{btVector3(0, 0, 1), 0};
  std::unique_ptr<btRigidBody> ground_;
  std::vector<GroupBody> groups_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<std::unique_ptr<btHingeConstraint>> hinges_;
};

}  // namespace

std::unique_ptr<CreatureWorld> BuildRigidGroupWorld(const CreatureLayout& layout,
                                                    const SimConfig& config) {
  return std::make_unique<RigidGroupWorld>(layout, config);
}

}  // namespace molecube::sim
