// CreatureWorld as one btRigidBody per rigid group (a compound of hulls)
// joined by motorized hinge constraints: the representation measured
// fastest here (docs/simulation.md). Bullet supplies the bodies, the hinges
// and the sequential-impulse solver; the contacts come from GroundContacts
// and SelfCollision, which know the creature's geometry, so the step below
// runs no broadphase, collision dispatch or island search: they were a third
// of its cost and find nothing those two do not.
#include <memory>
#include <vector>

#include <btBulletDynamicsCommon.h>

#include "common/representations/rigid_groups_spec.h"
#include "worker/sim/bullet_eigen.h"
#include "worker/sim/creature_solver.h"
#include "worker/sim/creature_world.h"
#include "worker/sim/ground_contacts.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/self_collision.h"
#include "worker/sim/world_settings.h"

namespace molecube::sim {

namespace {

class RigidGroupWorld final : public CreatureWorld {
 public:
  RigidGroupWorld(const CreatureLayout& layout, const SimConfig& config,
                  const GroundSurface* surface)
      : config_(config), collision_config_(SmallCollisionPools()), dispatcher_(&collision_config_) {
    CreatureSolver::Configure(config, &solver_info_);
    if (config.motor.model == MotorModel::kDcServo)
      solver_.UseDcServos(config.motor.no_load_speed_rad_s);
    ground_ = MakeGround(config, &ground_shape_);

    bodies_info_ = BuildCreatureBodies(layout, config);
    const std::vector<GroupBody>& groups = bodies_info_.groups;
    const btVector3 gravity = Gravity(config);
    for (const GroupBody& group : groups) {
      btRigidBody::btRigidBodyConstructionInfo info(
          static_cast<btScalar>(group.mass), nullptr, group.shape.get(),
          ToBullet(Eigen::Vector3d(group.principal_inertia)));
      info.m_startWorldTransform = ToBullet(group.frame);
      // (The contacts set their friction themselves: the config's.)
      info.m_restitution = static_cast<btScalar>(config.restitution);
      auto body = std::make_unique<btRigidBody>(info);
      body->setGravity(gravity);
      // Bodies never sleep: a motor target change would not wake them.
      body->setActivationState(DISABLE_DEACTIVATION);
      body_pointers_.push_back(body.get());
      bodies_.push_back(std::move(body));
    }
    const std::vector<const btCollisionObject*> body_of_group(body_pointers_.begin(),
                                                              body_pointers_.end());
    ground_contacts_ = std::make_unique<GroundContacts>(layout, bodies_info_.parts, body_of_group,
                                                        ground_.get(), surface, &dispatcher_,
                                                        ContactThreshold(config), config.friction);
    // Without self-collision it has no pairs of its own, only a task's boxes'.
    self_collision_ = std::make_unique<SelfCollision>(
        layout, bodies_info_.parts, body_of_group, &dispatcher_, ContactThreshold(config),
        config.friction, /*creature_pairs=*/config.self_collision);
    const btScalar max_impulse =
        static_cast<btScalar>(config.motor_max_torque_nm * config.PhysicsStepS());
    for (const Joint& joint : layout.joints) {
      const Eigen::Isometry3d frame = JointFrame(joint);
      btRigidBody& plus = *bodies_[joint.plus_group];
      btRigidBody& minus = *bodies_[joint.minus_group];
      auto hinge = std::make_unique<btHingeConstraint>(
          plus, minus, ToBullet(groups[joint.plus_group].frame.inverse() * frame),
          ToBullet(groups[joint.minus_group].frame.inverse() * frame),
          /*useReferenceFrameA=*/false);
      hinge->enableAngularMotor(true, 0, max_impulse);
      // The joint axis in the "-" group's frame, for JointVelocity.
      joint_rates_.push_back(
          {&plus, &minus,
           ToBullet(Eigen::Vector3d(groups[joint.minus_group].frame.linear().transpose() *
                                    joint.axis))});
      constraints_.push_back(hinge.get());
      hinges_.push_back(std::move(hinge));
    }
  }

  ~RigidGroupWorld() override {
    // Both release their manifolds to the dispatcher, which outlives them,
    // before the boxes they point at go.
    self_collision_.reset();
    ground_contacts_.reset();
  }

  void SetMotorTarget(int joint, double velocity) override {
    // Bullet drives the velocity of body A (the "+" group) relative to B
    // about the frame's z; its angle has the opposite sign convention.
    hinges_[joint]->setMotorTargetVelocity(static_cast<btScalar>(-velocity));
  }

  double JointAngle(int joint) const override { return -hinges_[joint]->getHingeAngle(); }

  // The hinge's angle turns positive (JointAngle) as the "-" half turns
  // about the layout's axis relative to the "+" half.
  double JointVelocity(int joint) const override {
    const JointRate& r = joint_rates_[static_cast<size_t>(joint)];
    const btVector3 axis = r.minus->getWorldTransform().getBasis() * r.axis_in_minus;
    return (r.minus->getAngularVelocity() - r.plus->getAngularVelocity()).dot(axis);
  }

  // time_step_s: solver.substeps physics steps.
  void Step() override {
    for (int substep = 0; substep < config_.solver.substeps; ++substep)
      PhysicsStep();
  }

 private:
  // One physics step as btDiscreteDynamicsWorld takes it (gravity, contacts
  // at the current poses, the solver, which also integrates the velocities,
  // then the positions), without its collision pipeline. Damping is 0 and
  // bodies never sleep, so those passes are left out too.
  void PhysicsStep() {
    const btScalar dt = solver_info_.m_timeStep;
    for (btRigidBody* body : body_pointers_)
      body->applyGravity();
    ground_contacts_->Update();
    self_collision_->Update();
    touching_.clear();
    const int manifolds = dispatcher_.getNumManifolds();
    for (int i = 0; i < manifolds; ++i) {
      btPersistentManifold* manifold = dispatcher_.getManifoldByIndexInternal(i);
      if (manifold->getNumContacts() == 0)
        continue;
      touching_.push_back(manifold);
      // Bullet would multiply the two bodies' coefficients (e^2 for a
      // creature on the ground): the config's is the one in force.
      if (config_.restitution > 0)
        for (int p = 0; p < manifold->getNumContacts(); ++p)
          manifold->getContactPoint(p).m_combinedRestitution =
              static_cast<btScalar>(config_.restitution);
    }
    solver_.solveGroup(reinterpret_cast<btCollisionObject**>(body_pointers_.data()),
                       static_cast<int>(body_pointers_.size()), touching_.data(),
                       static_cast<int>(touching_.size()), constraints_.data(),
                       static_cast<int>(constraints_.size()), solver_info_, nullptr, &dispatcher_);
    for (btRigidBody* body : body_pointers_) {
      btTransform next;
      body->predictIntegratedTransform(dt, next);
      body->proceedToTransform(next);
      body->clearForces();
    }
  }

 public:
  GroupState Group(int group) const override {
    const btRigidBody& body = *bodies_[group];
    const Eigen::Isometry3d pose = ToEigen(body.getCenterOfMassTransform());
    return {ToEigen(body.getCenterOfMassPosition()), ToEigen(body.getLinearVelocity()),
            ToEigen(body.getAngularVelocity()), pose * bodies_info_.groups[group].frame.inverse()};
  }

  std::vector<int> GroundContactPoints() const override {
    return ground_contacts_->PointsByGroup(static_cast<int>(bodies_info_.groups.size()));
  }

  // A box is one more body for the solver, with its hull's corners on the
  // ground and its hull against every part of the creature.
  int AddBox(const BoxBody& box) override {
    const double margin = kCollisionMarginFraction * config_.module_size_m;
    AddedBox& added = boxes_.emplace_back();
    added.size = box.size;
    std::vector<btVector3> corners;
    added.shape = BoxHull(box, margin, &corners);
    const Eigen::Vector3d inertia = BoxInertia(box);
    btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(box.mass_kg), nullptr,
                                                  added.shape.get(), ToBullet(inertia));
    info.m_startWorldTransform = ToBullet(box.pose);
    info.m_restitution = static_cast<btScalar>(config_.restitution);
    added.body = std::make_unique<btRigidBody>(info);
    added.body->setGravity(Gravity(config_));
    added.body->setActivationState(DISABLE_DEACTIVATION);
    body_pointers_.push_back(added.body.get());
    ground_contacts_->AddBody(added.body.get(), corners, box.friction);
    self_collision_->AddObstacle(added.body.get(), added.shape.get(), box.friction);
    return static_cast<int>(boxes_.size()) - 1;
  }

  int BoxCount() const override { return static_cast<int>(boxes_.size()); }

  GroupState Box(int box) const override {
    const btRigidBody& body = *boxes_[static_cast<size_t>(box)].body;
    const Eigen::Isometry3d pose = ToEigen(body.getCenterOfMassTransform());
    return {pose.translation(), ToEigen(body.getLinearVelocity()),
            ToEigen(body.getAngularVelocity()), pose};
  }

  Eigen::Vector3d BoxSize(int box) const override { return boxes_[static_cast<size_t>(box)].size; }

 private:
  SimConfig config_;
  btDefaultCollisionConfiguration collision_config_;
  btCollisionDispatcher dispatcher_;
  CreatureSolver solver_;
  btContactSolverInfo solver_info_;
  btStaticPlaneShape ground_shape_{btVector3(0, 0, 1), 0};
  std::unique_ptr<btRigidBody> ground_;
  CreatureBodies bodies_info_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<btRigidBody*> body_pointers_;
  std::vector<std::unique_ptr<btHingeConstraint>> hinges_;
  struct JointRate {
    const btRigidBody* plus;
    const btRigidBody* minus;
    btVector3 axis_in_minus;
  };
  std::vector<JointRate> joint_rates_;
  std::vector<btTypedConstraint*> constraints_;
  std::unique_ptr<GroundContacts> ground_contacts_;
  std::unique_ptr<SelfCollision> self_collision_;
  struct AddedBox {
    Eigen::Vector3d size;
    std::unique_ptr<btConvexHullShape> shape;
    std::unique_ptr<btRigidBody> body;
  };
  std::vector<AddedBox> boxes_;  // a task's (PUSH's)
  std::vector<btPersistentManifold*> touching_;
};

}  // namespace

std::unique_ptr<CreatureWorld> BuildRigidGroupWorld(const CreatureLayout& layout,
                                                    const SimConfig& config,
                                                    const GroundSurface* ground) {
  return std::make_unique<RigidGroupWorld>(layout, config, ground);
}

namespace {
const bool kRegistered = RegisterWorld(RigidGroupsSpec::kKind, BuildRigidGroupWorld);
}  // namespace

}  // namespace molecube::sim
