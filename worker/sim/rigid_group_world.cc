// CreatureWorld as one btRigidBody per rigid group (a compound of hulls)
// joined by motorized hinge constraints: the representation measured
// fastest here (docs/simulation.md).
#include <btBulletDynamicsCommon.h>

#include <memory>
#include <vector>

#include "worker/sim/bullet_eigen.h"
#include "worker/sim/creature_world.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/self_collision.h"
#include "worker/sim/world_settings.h"

namespace molecube::sim {

namespace {

class RigidGroupWorld final : public CreatureWorld {
 public:
  RigidGroupWorld(const CreatureLayout& layout, const SimConfig& config)
      : config_(config),
        dispatcher_(&collision_config_),
        world_(&dispatcher_, &broadphase_, &solver_, &collision_config_) {
    ConfigureWorld(config, &world_);
    ground_ = MakeGround(config, &ground_shape_);
    world_.addRigidBody(ground_.get(), kGroundFilter, kAllFilters);

    bodies_info_ = BuildCreatureBodies(layout, config);
    const std::vector<GroupBody>& groups = bodies_info_.groups;
    for (const GroupBody& group : groups) {
      btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(group.mass), nullptr,
                                                    group.shape.get(),
                                                    ToBullet(Eigen::Vector3d(group.principal_inertia)));
      info.m_startWorldTransform = ToBullet(group.frame);
      info.m_friction = static_cast<btScalar>(config.friction);
      info.m_restitution = static_cast<btScalar>(config.restitution);
      auto body = std::make_unique<btRigidBody>(info);
      // A motor target change does not wake a sleeping body: never sleep.
      body->setActivationState(DISABLE_DEACTIVATION);
      // Bullet pairs creature bodies only with the ground; SelfCollision
      // handles the pairs among them.
      world_.addRigidBody(body.get(), kCreatureFilter, kGroundFilter);
      bodies_.push_back(std::move(body));
    }
    if (config.self_collision) {
      std::vector<const btCollisionObject*> body_of_group;
      for (const auto& body : bodies_) body_of_group.push_back(body.get());
      self_collision_ = std::make_unique<SelfCollision>(layout, bodies_info_.parts, body_of_group,
                                                        &dispatcher_, ContactThreshold(config));
    }
    const btScalar max_impulse =
        static_cast<btScalar>(config.motor_max_torque_nm * config.time_step_s);
    for (const Joint& joint : layout.joints) {
      const Eigen::Isometry3d frame = JointFrame(joint);
      btRigidBody& plus = *bodies_[joint.plus_group];
      btRigidBody& minus = *bodies_[joint.minus_group];
      auto hinge = std::make_unique<btHingeConstraint>(
          plus, minus, ToBullet(groups[joint.plus_group].frame.inverse() * frame),
          ToBullet(groups[joint.minus_group].frame.inverse() * frame),
          /*useReferenceFrameA=*/false);
      hinge->enableAngularMotor(true, 0, max_impulse);
      // Collisions between the two groups stay on: the filter drops only
      // the pairs of directly joined modules.
      world_.addConstraint(hinge.get(), /*disableCollisionsBetweenLinkedBodies=*/false);
      hinges_.push_back(std::move(hinge));
    }
  }

  ~RigidGroupWorld() override {
    self_collision_.reset();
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
    if (self_collision_) self_collision_->Update();
    world_.stepSimulation(static_cast<btScalar>(config_.time_step_s), 0,
                          static_cast<btScalar>(config_.time_step_s));
  }

  GroupState Group(int group) const override {
    const btRigidBody& body = *bodies_[group];
    const Eigen::Isometry3d pose = ToEigen(body.getCenterOfMassTransform());
    return {ToEigen(body.getCenterOfMassPosition()), ToEigen(body.getLinearVelocity()),
            pose * bodies_info_.groups[group].frame.inverse()};
  }

 private:
  SimConfig config_;
  btDefaultCollisionConfiguration collision_config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
  btStaticPlaneShape ground_shape_{btVector3(0, 0, 1), 0};
  std::unique_ptr<btRigidBody> ground_;
  CreatureBodies bodies_info_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<std::unique_ptr<btHingeConstraint>> hinges_;
  std::unique_ptr<SelfCollision> self_collision_;
};

}  // namespace

std::unique_ptr<CreatureWorld> BuildRigidGroupWorld(const CreatureLayout& layout,
                                                    const SimConfig& config) {
  return std::make_unique<RigidGroupWorld>(layout, config);
}

}  // namespace molecube::sim
