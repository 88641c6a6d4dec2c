// CreatureWorld as one articulated btMultiBody (Featherstone): the base is
// group 0, every other rigid group a link on a revolute joint. Exact joints,
// but measured 2-3x slower than rigid groups (docs/simulation.md): kept as
// the reference it is compared with, selected by SimConfig.representation.
#include <memory>
#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include "worker/sim/bullet_eigen.h"
#include "worker/sim/creature_world.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/self_collision.h"
#include "worker/sim/world_settings.h"

namespace molecube::sim {

namespace {

btQuaternion ToQuaternion(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q(rotation);
  return btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()),
                      static_cast<btScalar>(q.z()), static_cast<btScalar>(q.w()));
}

class MultiBodyWorld final : public CreatureWorld {
 public:
  MultiBodyWorld(const CreatureLayout& layout, const SimConfig& config)
      : config_(config),
        dispatcher_(&collision_config_),
        world_(&dispatcher_, &broadphase_, &solver_, &collision_config_) {
    ConfigureWorld(config, &world_);
    ground_ = MakeGround(config, &ground_shape_);
    world_.addRigidBody(ground_.get(), kGroundFilter, kAllFilters);
    CreatureBodies bodies = BuildCreatureBodies(layout, config);
    groups_ = std::move(bodies.groups);
    hulls_ = std::move(bodies.hulls);

    // Links follow the breadth-first group order, so a parent link always
    // has a smaller index than its children (btMultiBody requires it).
    const int links = layout.group_count - 1;
    link_of_group_.assign(layout.group_count, -1);
    for (int k = 1; k < layout.group_count; ++k)
      link_of_group_[layout.group_order[k]] = k - 1;
    const GroupBody& base = groups_[0];
    body_ = std::make_unique<btMultiBody>(links, static_cast<btScalar>(base.mass),
                                          ToBullet(Eigen::Vector3d(base.principal_inertia)),
                                          /*fixedBase=*/false, /*canSleep=*/false);
    body_->setBasePos(ToBullet(Eigen::Vector3d(base.frame.translation())));
    body_->setWorldToBaseRot(ToQuaternion(base.frame.linear().transpose()));
    joint_link_.assign(layout.joints.size(), -1);
    for (int k = 1; k < layout.group_count; ++k) {
      const int g = layout.group_order[k];
      const int parent = layout.group_parent[g];
      const Joint& joint = layout.joints[layout.group_parent_joint[g]];
      const Eigen::Isometry3d& child_frame = groups_[g].frame;
      const Eigen::Isometry3d& parent_frame = groups_[parent].frame;
      // q > 0 turns the link about its axis relative to its parent; with the
      // axis flipped when the link holds the "-" half, q is always the "+"
      // half's angle relative to the "-" half.
      const double sign = joint.plus_group == g ? 1.0 : -1.0;
      const Eigen::Matrix3d parent_to_child =
          child_frame.linear().transpose() * parent_frame.linear();
      body_->setupRevolute(
          k - 1, static_cast<btScalar>(groups_[g].mass),
          ToBullet(Eigen::Vector3d(groups_[g].principal_inertia)), link_of_group_[parent],
          ToQuaternion(parent_to_child),
          ToBullet(Eigen::Vector3d(child_frame.linear().transpose() * (sign * joint.axis))),
          ToBullet(Eigen::Vector3d(parent_frame.linear().transpose() *
                                   (joint.anchor - parent_frame.translation()))),
          ToBullet(Eigen::Vector3d(child_frame.linear().transpose() *
                                   (child_frame.translation() - joint.anchor))),
          /*disableParentCollision=*/false);
      joint_link_[layout.group_parent_joint[g]] = k - 1;
    }
    body_->setLinearDamping(0);
    body_->setAngularDamping(0);
    body_->setHasSelfCollision(true);
    body_->finalizeMultiDof();
    world_.addMultiBody(body_.get());

    for (int g = 0; g < layout.group_count; ++g) {
      auto collider =
          std::make_unique<btMultiBodyLinkCollider>(body_.get(), g == 0 ? -1 : link_of_group_[g]);
      collider->setCollisionShape(groups_[g].shape.get());
      collider->setWorldTransform(ToBullet(groups_[g].frame));
      collider->setFriction(static_cast<btScalar>(config.friction));
      collider->setRestitution(static_cast<btScalar>(config.restitution));
      world_.addCollisionObject(collider.get(), kCreatureFilter, kGroundFilter);
      if (g == 0) {
        body_->setBaseCollider(collider.get());
      } else {
        body_->getLink(link_of_group_[g]).m_collider = collider.get();
      }
      colliders_.push_back(std::move(collider));
    }
    const btScalar max_impulse =
        static_cast<btScalar>(config.motor_max_torque_nm * config.time_step_s);
    for (size_t j = 0; j < layout.joints.size(); ++j) {
      auto motor =
          std::make_unique<btMultiBodyJointMotor>(body_.get(), joint_link_[j], 0, max_impulse);
      world_.addMultiBodyConstraint(motor.get());
      motors_.push_back(std::move(motor));
    }
    if (config.self_collision) {
      std::vector<const btCollisionObject*> body_of_group;
      for (const auto& collider : colliders_)
        body_of_group.push_back(collider.get());
      self_collision_ =
          std::make_unique<SelfCollision>(layout, bodies.parts, body_of_group, &dispatcher_,
                                          ContactThreshold(config), config.friction);
    }
    UpdateGroupStates();
    previous_com_ = com_;
    previous_pose_ = pose_;
  }

  ~MultiBodyWorld() override {
    self_collision_.reset();
    for (auto& motor : motors_)
      world_.removeMultiBodyConstraint(motor.get());
    for (auto& collider : colliders_)
      world_.removeCollisionObject(collider.get());
    world_.removeMultiBody(body_.get());
    world_.removeRigidBody(ground_.get());
  }

  void SetMotorTarget(int joint, double velocity) override {
    motors_[joint]->setVelocityTarget(static_cast<btScalar>(velocity));
  }

  double JointAngle(int joint) const override { return body_->getJointPos(joint_link_[joint]); }
  double JointVelocity(int joint) const override { return body_->getJointVel(joint_link_[joint]); }

  void Step() override {
    previous_com_ = com_;
    previous_pose_ = pose_;
    if (self_collision_)
      self_collision_->Update();
    world_.stepSimulation(static_cast<btScalar>(config_.time_step_s), 0,
                          static_cast<btScalar>(config_.time_step_s));
    UpdateGroupStates();
  }

  GroupState Group(int group) const override {
    // Velocities from the last step's motion (the links' own are in joint
    // space).
    const Eigen::AngleAxisd turn(pose_[group].linear() *
                                 previous_pose_[group].linear().transpose());
    return {com_[group], (com_[group] - previous_com_[group]) / config_.time_step_s,
            turn.axis() * turn.angle() / config_.time_step_s,
            pose_[group] * groups_[group].frame.inverse()};
  }

 private:
  void UpdateGroupStates() {
    com_.resize(groups_.size());
    pose_.resize(groups_.size());
    for (size_t g = 0; g < groups_.size(); ++g) {
      pose_[g] = ToEigen(colliders_[g]->getWorldTransform());
      com_[g] = pose_[g].translation();
    }
  }

  SimConfig config_;
  btDefaultCollisionConfiguration collision_config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btMultiBodyConstraintSolver solver_;
  btMultiBodyDynamicsWorld world_;
  btStaticPlaneShape ground_shape_{btVector3(0, 0, 1), 0};
  std::unique_ptr<btRigidBody> ground_;
  std::vector<GroupBody> groups_;
  std::vector<std::unique_ptr<btConvexHullShape>> hulls_;  // the parts of groups_' shapes
  std::unique_ptr<btMultiBody> body_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors_;
  std::vector<int> link_of_group_;
  std::vector<int> joint_link_;
  std::unique_ptr<SelfCollision> self_collision_;
  std::vector<double> joint_sign_;
  std::vector<Eigen::Vector3d> com_, previous_com_;
  std::vector<Eigen::Isometry3d> pose_, previous_pose_;
};

}  // namespace

std::unique_ptr<CreatureWorld> BuildMultiBodyWorld(const CreatureLayout& layout,
                                                   const SimConfig& config) {
  return std::make_unique<MultiBodyWorld>(layout, config);
}

}  // namespace molecube::sim
