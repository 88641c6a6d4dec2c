// CreatureWorld in reduced coordinates (ArticulatedTree): the creature is
// one tree, rooted at its central group, with a revolute joint per molecube
// (a scene of several creatures is one tree each); each box of a task is a
// tree of one body. Nothing holds the hinges together,
// since they cannot come apart, and every contact and motor row is solved
// against the tree's mass, not one body's: a row's effective mass is
// 1 / (J M⁻¹ Jᵀ), with M the joint-space mass matrix, factorised once per
// step. The contacts come from GroundContacts and SelfCollision, as in the
// rigid groups' world, on collision objects that follow the bodies.
//
// A step of time_step_s:
//   0. with connectors (connectors.h), the welds released and captured;
//   1. contacts at the current poses (collision once per step), less those
//      between two welded bodies;
//   2. M and the bias forces f (gravity, gyroscopic and velocity-product
//      terms), M + h D factorised without fill-in (tree_factor.h), with D
//      the DC servos' back-EMF damping T / ω₀ on their joints (implicit)
//      and h the substep;
//   3. the motor, weld, contact and friction rows: y = L⁻ᵀ Jᵀ and their
//      effective masses;
// then, in each of the solver's substeps (symplectic Euler, like Bullet's):
//   4. the free velocity q̇* = q̇ + (M + h D)⁻¹ h (f − D q̇);
//   5. each contact's distance now, from how far its two points have
//      moved along its normal since the collision;
//   6. projected Gauss-Seidel on the rows, each started from its last
//      impulse: a motor tracks its command within ±T h; a contact pushes,
//      never pulls; friction lies in the disc |f| ≤ μ N;
//   7. penetration and the welds' drift removed on push velocities that
//      move the bodies this substep and are forgotten (split impulse);
//   8. positions integrated at the substep's end velocity;
// and after the last substep, each weld that ended at a limit broken.
// A weld is six rows over its two bodies' coordinates, whichever trees
// they are in: one that closes a loop through the creature's own joints is
// solved like any other, with its drift removed by the push pass.
// The substeps share one linearisation, the step's start's (M, f, the
// rows' directions and lever arms, which contacts exist), as Box2D v3's
// soft step shares its contact set and masses: what they refine is the
// contacts' and motors' impulses, the contacts' distances and the
// positions. docs/simulation.md measures both halvings, the substep's and
// the whole step's.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include <btBulletDynamicsCommon.h>

#include "common/lattice.h"
#include "common/representations/articulated_spec.h"
#include "worker/sim/articulated_solver.h"
#include "worker/sim/articulated_tree.h"
#include "worker/sim/bullet_eigen.h"
#include "worker/sim/connectors.h"
#include "worker/sim/creature_world.h"
#include "worker/sim/ground_contacts.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/self_collision.h"
#include "worker/sim/tree_factor.h"
#include "worker/sim/world_settings.h"

namespace molecube::sim {

namespace {

// The share of a penetration the push pass removes per step (Bullet's
// split-impulse default, m_erp2).
constexpr double kPenetrationErp = 0.8;

// A contact between two bodies of the world (a creature's own, or a
// creature and a box) starts its next step's solve from its last impulse,
// as the ground's do, but from no more than this many times the weight of
// everything in the world over a substep. Such a contact acts on the few
// joints between its two bodies, so a jam of several (a joint wedged
// between two of its neighbours' faces) leaves its normal and friction rows
// an internal impulse the velocities do not see, and friction and normal
// raise each other through it step by step: a 29-module creature jammed so
// grew one from 1 to 4900 N*s over 600 steps (its weight is 1.5 N*s per
// substep), and it launched itself when the jam let go. Over 220 evolved
// creatures (the last generations of the quick files' and the paper's
// runs) the largest impulse between two bodies was a median 9x the weight
// (22x at the 90th percentile), so the cap leaves most contacts' solves as
// they were, and it holds that jam to 12x. Starting every body contact from
// 0.97 of its impulse held the jam too, but a resting contact then gave a
// little each step, and a 30-module still creature of the validation suite
// crept 3 modules on it; a cap of 1x clipped contacts a motor presses.
constexpr double kBodyContactWarmStartCap = 10.0;

// The creature's groups as a tree hung from `root`: breadth first, each
// group's parent and the joint to it (-1 at the root).
struct Rooting {
  std::vector<int> order, parent, parent_joint;
  long depth_sum = 0;  // Σ over the groups of their joints to the root
};

// Each group's neighbours: (group, the joint between).
using Links = std::vector<std::vector<std::pair<int, int>>>;

Rooting RootedAt(const Links& links, int root) {
  const size_t count = links.size();
  Rooting rooting;
  rooting.parent.assign(count, -1);
  rooting.parent_joint.assign(count, -1);
  std::vector<int> depth(count, -1);
  depth[static_cast<size_t>(root)] = 0;
  rooting.order.push_back(root);
  for (size_t next = 0; next < rooting.order.size(); ++next) {
    const int g = rooting.order[next];
    for (const auto& [other, joint] : links[static_cast<size_t>(g)]) {
      if (depth[static_cast<size_t>(other)] >= 0)
        continue;
      depth[static_cast<size_t>(other)] = depth[static_cast<size_t>(g)] + 1;
      rooting.parent[static_cast<size_t>(other)] = g;
      rooting.parent_joint[static_cast<size_t>(other)] = joint;
      rooting.depth_sum += depth[static_cast<size_t>(other)];
      rooting.order.push_back(other);
    }
  }
  return rooting;
}

// Each tree of the layout (one per creature of a scene) rooted at its group
// with the smallest sum of depths (the lowest index among equals), the
// trees in the order of their lowest groups. The dynamics do not depend on
// the root (every row's J M⁻¹ Jᵀ is the same in any coordinates), but a
// row's coordinates are its body's path to the root, and every part of the
// solve costs their number: from the centre the paths are shortest.
Rooting CentreRooting(const CreatureLayout& layout) {
  const auto count = static_cast<size_t>(layout.group_count);
  Links links(count);
  for (size_t j = 0; j < layout.joints.size(); ++j) {
    const Joint& joint = layout.joints[j];
    links[static_cast<size_t>(joint.minus_group)].emplace_back(joint.plus_group,
                                                               static_cast<int>(j));
    links[static_cast<size_t>(joint.plus_group)].emplace_back(joint.minus_group,
                                                              static_cast<int>(j));
  }
  Rooting forest;
  forest.parent.assign(count, -1);
  forest.parent_joint.assign(count, -1);
  std::vector<bool> rooted(count, false);
  for (size_t first = 0; first < count; ++first) {
    if (rooted[first])
      continue;
    Rooting best = RootedAt(links, static_cast<int>(first));
    std::vector<int> tree = best.order;
    std::sort(tree.begin(), tree.end());
    for (int g : tree) {
      if (g == static_cast<int>(first))
        continue;
      Rooting candidate = RootedAt(links, g);
      if (candidate.depth_sum < best.depth_sum)
        best = std::move(candidate);
    }
    for (int g : best.order) {
      const auto k = static_cast<size_t>(g);
      rooted[k] = true;
      forest.order.push_back(g);
      forest.parent[k] = best.parent[k];
      forest.parent_joint[k] = best.parent_joint[k];
    }
    forest.depth_sum += best.depth_sum;
  }
  return forest;
}

class ArticulatedWorld final : public CreatureWorld {
 public:
  ArticulatedWorld(const CreatureLayout& layout, const SimConfig& config,
                   const GroundSurface* surface)
      : config_(config), collision_config_(SmallCollisionPools()), dispatcher_(&collision_config_) {
    ground_ = MakeGround(config, &ground_shape_);
    const btVector3 g = Gravity(config);
    gravity_ = Eigen::Vector3d(g.x(), g.y(), g.z());
    bodies_info_ = BuildCreatureBodies(layout, config);
    const std::vector<GroupBody>& groups = bodies_info_.groups;

    body_of_group_.assign(static_cast<size_t>(layout.group_count), -1);
    const Rooting rooting = CentreRooting(layout);
    for (int g_index : rooting.order) {
      const GroupBody& group = groups[static_cast<size_t>(g_index)];
      const int parent = rooting.parent[static_cast<size_t>(g_index)];
      int body = 0;
      if (parent < 0) {  // a creature's root
        body = tree_.AddRoot(group.mass, group.principal_inertia, group.frame);
      } else {
        const Joint& joint =
            layout.joints[static_cast<size_t>(rooting.parent_joint[static_cast<size_t>(g_index)])];
        // The joint's rate is (ω_minus − ω_plus) · axis (JointVelocity).
        const double sign = joint.minus_group == g_index ? 1.0 : -1.0;
        body = tree_.AddChild(body_of_group_[static_cast<size_t>(parent)], group.mass,
                              group.principal_inertia, group.frame, joint.anchor, joint.axis, sign);
      }
      body_of_group_[static_cast<size_t>(g_index)] = body;
    }
    for (const Joint& joint : layout.joints) {
      const int child = rooting.parent[static_cast<size_t>(joint.minus_group)] == joint.plus_group
                            ? joint.minus_group
                            : joint.plus_group;
      joint_body_.push_back(body_of_group_[static_cast<size_t>(child)]);
      joint_dof_.push_back(tree_.Dof(joint_body_.back()));
    }
    AddPaths();
    for (int body = 0; body < tree_.BodyCount(); ++body)
      world_mass_ += tree_.Mass(body);
    motor_target_.assign(layout.joints.size(), 0.0);
    motor_impulse_.assign(layout.joints.size(), 0.0);

    for (size_t g_index = 0; g_index < groups.size(); ++g_index) {
      auto object = std::make_unique<btCollisionObject>();
      object->setCollisionShape(groups[g_index].shape.get());
      objects_.push_back(std::move(object));
      objects_.back()->setUserIndex(body_of_group_[g_index]);
    }
    SyncObjects();
    std::vector<const btCollisionObject*> object_of_group;
    for (const auto& object : objects_)
      object_of_group.push_back(object.get());
    ground_contacts_ = std::make_unique<GroundContacts>(layout, bodies_info_.parts, object_of_group,
                                                        ground_.get(), surface, &dispatcher_,
                                                        ContactThreshold(config), config.friction);
    self_collision_ = std::make_unique<SelfCollision>(
        layout, bodies_info_.parts, object_of_group, &dispatcher_, ContactThreshold(config),
        config.friction, /*creature_pairs=*/config.self_collision);
    if (config.connectors.enabled)
      AddConnectors(layout);
  }

  ~ArticulatedWorld() override {
    self_collision_.reset();
    ground_contacts_.reset();
  }

  void SetMotorTarget(int joint, double velocity) override {
    motor_target_[static_cast<size_t>(joint)] = velocity;
  }
  double JointAngle(int joint) const override {
    return tree_.Angle(joint_dof_[static_cast<size_t>(joint)]);
  }
  double JointVelocity(int joint) const override {
    return tree_.Velocity()(joint_dof_[static_cast<size_t>(joint)]);
  }

  void Step() override { StepOnce(); }

  GroupState Group(int group) const override {
    const int body = body_of_group_[static_cast<size_t>(group)];
    const Eigen::Isometry3d& pose = tree_.Pose(body);
    return {pose.translation(), tree_.LinearVelocity(body), tree_.AngularVelocity(body),
            pose * bodies_info_.groups[static_cast<size_t>(group)].frame.inverse()};
  }

  std::vector<int> GroundContactPoints() const override {
    return ground_contacts_->PointsByGroup(static_cast<int>(bodies_info_.groups.size()));
  }

  int AddBox(const BoxBody& box) override {
    const double margin = kCollisionMarginFraction * config_.module_size_m;
    AddedBox& added = boxes_.emplace_back();
    added.size = box.size;
    std::vector<btVector3> corners;
    added.shape = BoxHull(box, margin, &corners);
    const Eigen::Vector3d inertia = BoxInertia(box);
    added.body = tree_.AddRoot(box.mass_kg, inertia, box.pose);
    world_mass_ += box.mass_kg;
    AddPaths();
    added.object = std::make_unique<btCollisionObject>();
    added.object->setCollisionShape(added.shape.get());
    added.object->setWorldTransform(ToBullet(box.pose));
    added.object->setUserIndex(added.body);
    ground_contacts_->AddBody(added.object.get(), corners, box.friction);
    self_collision_->AddObstacle(added.object.get(), added.shape.get(), box.friction);
    const int index = static_cast<int>(boxes_.size()) - 1;
    if (connectors_ != nullptr) {
      // Every face of a block is latched onto; none latches.
      for (int face = 0; face < kFaceCount; ++face) {
        const IntVec3 d = FaceDirection(face);
        const Eigen::Vector3d normal(d[0], d[1], d[2]);
        connectors_->AddFace({.block = index, .face = face}, added.body,
                             normal.cwiseProduct(box.size) / 2, normal, /*latches=*/false);
      }
    }
    return index;
  }

  int BoxCount() const override { return static_cast<int>(boxes_.size()); }

  GroupState Box(int box) const override {
    const int body = boxes_[static_cast<size_t>(box)].body;
    const Eigen::Isometry3d& pose = tree_.Pose(body);
    return {pose.translation(), tree_.LinearVelocity(body), tree_.AngularVelocity(body), pose};
  }

  Eigen::Vector3d BoxSize(int box) const override { return boxes_[static_cast<size_t>(box)].size; }

  void SetLatch(int module, bool on) override {
    if (connectors_ != nullptr)
      connectors_->SetLatch(module, on);
  }
  const std::vector<WeldEvent>& WeldEvents() const override {
    return connectors_ != nullptr ? connectors_->events() : CreatureWorld::WeldEvents();
  }
  void SenseConnectors(std::vector<uint8_t>* touching,
                       std::vector<uint8_t>* latched) const override {
    if (connectors_ == nullptr)
      return CreatureWorld::SenseConnectors(touching, latched);
    connectors_->Sense(Poses(), touching, latched);
  }
  std::vector<WeldState> Welds() const override {
    return connectors_ != nullptr ? connectors_->States(Poses(), config_.PhysicsStepS())
                                  : std::vector<WeldState>{};
  }

 private:
  // Each module's free faces as connectors on its group's body, in that
  // body's frame (the layout's are at assembly, where the bodies are now).
  void AddConnectors(const CreatureLayout& layout) {
    connectors_ = std::make_unique<Connectors>(config_.connectors, config_.module_size_m);
    for (const FreeFace& face : layout.free_faces) {
      const int body = body_of_group_[static_cast<size_t>(face.group)];
      const Eigen::Isometry3d to_body = tree_.Pose(body).inverse();
      connectors_->AddFace({.module = face.module, .face = face.face}, body, to_body * face.centre,
                           to_body.linear() * face.normal, face.latches);
    }
    connectors_->SetJoined(layout.joined);
  }
  Connectors::Poses Poses() const {
    return [this](int body) -> const Eigen::Isometry3d& {
      return tree_.Pose(body);
    };
  }

  // This step's contacts, by the solver's contact index: where each point
  // sits on its two bodies, so that a substep knows their distance.
  struct ContactPoint {
    btManifoldPoint* point = nullptr;
    int a = -1, b = -1;                // bodies; -1 for the ground
    Eigen::Vector3d normal;            // world, on b
    Eigen::Vector3d local_a, local_b;  // in the body's frame (world for the ground)
    double distance = 0;               // the collision's, at the step's start
    double gap = 0;                    // Gap() at the step's start
  };

  void SyncObjects() {
    for (size_t g = 0; g < objects_.size(); ++g)
      objects_[g]->setWorldTransform(ToBullet(tree_.Pose(body_of_group_[g])));
    for (AddedBox& box : boxes_)
      box.object->setWorldTransform(ToBullet(tree_.Pose(box.body)));
  }

  // The body a collision object follows (its user index), -1 for the ground
  // (Bullet's default).
  static int BodyOf(const btCollisionObject* object) { return object->getUserIndex(); }

  // One step of time_step_s: contacts, M and the rows once, at the
  // step's start, then `substeps` substeps of the integrator, each with its
  // own free velocity, solve and positions (Substep).
  void StepOnce() {
    const double h = config_.PhysicsStepS();
    const int n = tree_.DofCount();
    ++steps_;
    if (connectors_ != nullptr)
      connectors_->Update(steps_, Poses());
    ground_contacts_->Update();
    self_collision_->Update();
    if (!Linearise(h))
      return;
    ++step_;
    solver_.Begin(n);
    row_scratch_.setZero(n, 3);
    body_scratch_.setZero(n, 6);
    AddMotorRows(h);
    AddWeldRows(h);
    AddContacts(h);
    solver_.Prepare(factor_);
    for (int substep = 0; substep < config_.solver.substeps; ++substep)
      Substep(h);
    KeepImpulses();
    BreakWelds(h);
    SyncObjects();
  }

  // Six rows per weld at its anchor (connectors.h): the anchor's velocity
  // on its latching body less that on the other along x, y, z, then
  // `arm` times the two bodies' relative angular velocity about them, each
  // warm-started with its last impulse.
  void AddWeldRows(double h) {
    if (connectors_ == nullptr)
      return;
    const ConnectorSpec& spec = config_.connectors;
    const double arm = config_.module_size_m;
    Eigen::Matrix<double, 6, 3> linear, angular;
    linear << Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Zero();
    angular << Eigen::Matrix3d::Zero(), arm * Eigen::Matrix3d::Identity();
    for (const Connectors::Weld& weld : connectors_->welds()) {
      const int a = weld.body_a, b = weld.body_b;
      // Pressed together, the faces carry the load themselves (the impulse
      // on the latching body away from the other), and resist tipping at
      // half a module's lever.
      const int w = solver_.AddWeld(1.0 / tree_.Mass(a) + 1.0 / tree_.Mass(b),
                                    spec.break_force_n * h, spec.break_torque_nm * h, arm,
                                    -connectors_->LatchingNormal(weld, Poses()), arm / 2);
      Support(Path(a), Path(b), &support_);
      for (int half = 0; half < 2; ++half) {
        const Eigen::Matrix<double, 6, 3>& weights = half == 0 ? linear : angular;
        AddTwistRows(a, tree_.Pose(a) * weld.anchor_a, weights, 1.0);
        AddTwistRows(b, tree_.Pose(b) * weld.anchor_b, weights, -1.0);
        for (int k = 0; k < 3; ++k) {
          const int index = 3 * half + k;
          SolverRow& row = solver_.WeldRow(w, index);
          TakeRow(support_, k, &row);
          // The angular rows' impulse is the torque's over the arm.
          row.impulse = weld.impulse[static_cast<size_t>(index)] / (half == 0 ? 1.0 : arm);
        }
      }
    }
  }

  // Each weld's rows at this substep: hold the two bodies together, and
  // push its drift out (the anchors apart, the turn since capture).
  void SetWeldTargets(double h) {
    const double arm = config_.module_size_m;
    const auto& welds = connectors_->welds();
    for (size_t w = 0; w < welds.size(); ++w) {
      Eigen::Vector3d drift, turn;
      connectors_->Error(welds[w], Poses(), &drift, &turn);
      for (int k = 0; k < 6; ++k) {
        SolverRow& row = solver_.WeldRow(static_cast<int>(w), k);
        row.free_velocity = RowSolver::Velocity(row, lowered_);
        row.target = 0;
        row.push_target = -kPenetrationErp * (k < 3 ? drift(k) : arm * turn(k - 3)) / h;
      }
    }
  }

  // Each weld's impulses kept to warm-start the next step, and each that
  // ended its last substep at a limit broken (its load then, in N and N*m).
  void BreakWelds(double h) {
    if (connectors_ == nullptr)
      return;
    auto& welds = connectors_->welds();
    for (size_t w = welds.size(); w-- > 0;) {
      Eigen::Matrix<double, 6, 1> impulse;  // N*s, then N*m*s
      for (int k = 0; k < 6; ++k) {
        impulse(k) =
            solver_.WeldRow(static_cast<int>(w), k).impulse * (k < 3 ? 1.0 : config_.module_size_m);
        welds[w].impulse[static_cast<size_t>(k)] = impulse(k);
      }
      if (solver_.WeldAtLimit(static_cast<int>(w))) {
        const Eigen::Vector3d press = -connectors_->LatchingNormal(welds[w], Poses());
        connectors_->Break(steps_, w, RowSolver::Loaded(impulse.head<3>(), press).norm() / h,
                           impulse.tail<3>().norm() / h);
      }
    }
  }

  // The step's mass matrix M (with a DC servo's implicit damping), its
  // factor and the bias forces; false for a diverged state.
  bool Linearise(double h) {
    // The solve is in root-body coordinates (articulated_tree.h), and
    // every substep's on the step's M, bias forces and rows: one
    // linearisation, whose velocities the substeps convert to the state
    // with the map it was made with (so that the contacts between a
    // tree's own bodies keep its linear momentum exactly).
    tree_.SolveVelocity(&start_);
    tree_.CurrentVelocityMap(&velocity_map_);
    tree_.MassMatrix(&mass_);
    tree_.BiasForces(gravity_, &forces_);
    if (config_.motor.model == MotorModel::kDcServo) {
      for (int dof : joint_dof_)
        mass_(dof, dof) += h * ServoDamping();
    }
    if (!factor_.Compute(mass_, tree_.DofParents())) {
      // A diverged state (non-finite poses or velocities): left for the
      // simulator's stability check to report, not solved.
      tree_.Velocity().setConstant(std::numeric_limits<double>::quiet_NaN());
      tree_.Update();
      return false;
    }
    return true;
  }

  // One row per motor, warm-started with its last impulse.
  void AddMotorRows(double h) {
    // Motors: the joint's rate meets the command within ±T h (for a DC
    // servo, the part of its torque beyond its implicit back-EMF).
    const double stall_impulse = config_.motor_max_torque_nm * h;
    for (size_t j = 0; j < joint_dof_.size(); ++j) {
      SolverRow& row = solver_.AddMotor();
      row_scratch_(joint_dof_[j], 0) = 1;
      factor_.TransposeSolve(Path(joint_body_[j]), &row_scratch_);
      TakeRow(Path(joint_body_[j]), 0, &row);
      row.lower = -stall_impulse;
      row.upper = stall_impulse;
      row.impulse = motor_impulse_[j];
    }
  }

  // Three rows (normal, two tangents) per contact point of the step's
  // manifolds, warm-started with the point's impulses.
  void AddContacts(double h) {
    const double body_contact_cap = kBodyContactWarmStartCap * world_mass_ * gravity_.norm() * h;
    contacts_.clear();
    for (int m = 0; m < dispatcher_.getNumManifolds(); ++m) {
      btPersistentManifold* manifold = dispatcher_.getManifoldByIndexInternal(m);
      const int a = BodyOf(manifold->getBody0());
      const int b = BodyOf(manifold->getBody1());
      if (WeldedTogether(a, b))
        continue;
      for (int p = 0; p < manifold->getNumContacts(); ++p) {
        btManifoldPoint& point = manifold->getContactPoint(p);
        ContactPoint& contact = contacts_.emplace_back();
        contact.point = &point;
        contact.a = a;
        contact.b = b;
        contact.normal = ToEigen(point.m_normalWorldOnB).normalized();
        contact.distance = point.getDistance();
        const Eigen::Vector3d on_a = ToEigen(point.getPositionWorldOnA());
        const Eigen::Vector3d on_b = ToEigen(point.getPositionWorldOnB());
        contact.local_a = a >= 0 ? Eigen::Vector3d(tree_.Pose(a).inverse() * on_a) : on_a;
        contact.local_b = b >= 0 ? Eigen::Vector3d(tree_.Pose(b).inverse() * on_b) : on_b;
        contact.gap = Gap(contact);
        Eigen::Vector3d t1, t2;
        TangentBasis(contact.normal, &t1, &t2);
        const double free_inverse_mass =
            (a >= 0 ? 1.0 / tree_.Mass(a) : 0.0) + (b >= 0 ? 1.0 / tree_.Mass(b) : 0.0);
        const int row = solver_.AddContact(point.m_combinedFriction, free_inverse_mass);
        Eigen::Matrix3d directions;
        directions << contact.normal, t1, t2;
        // The rows are the point's velocity on a less that on b along each
        // direction: over a body's twist V, wᵀ V with w = (n, r × n). So
        // y = L⁻ᵀ Jᵀ = Y_a w_a − Y_b w_b.
        if (a >= 0)
          AddContactRows(a, on_a, directions, 1.0);
        if (b >= 0)
          AddContactRows(b, on_b, directions, -1.0);
        Support(a >= 0 ? Path(a) : kNoDofs, b >= 0 ? Path(b) : kNoDofs, &support_);
        for (int k = 0; k < 3; ++k)
          TakeRow(support_, k, &solver_.ContactRow(row, k));
        double warm = 1.0;
        if (a >= 0 && b >= 0 && point.m_appliedImpulse > body_contact_cap)
          warm = body_contact_cap / point.m_appliedImpulse;
        solver_.ContactRow(row, 0).impulse = warm * point.m_appliedImpulse;
        solver_.ContactRow(row, 1).impulse = warm * point.m_appliedImpulseLateral1;
        solver_.ContactRow(row, 2).impulse = warm * point.m_appliedImpulseLateral2;
      }
    }
  }

  // Two welded bodies move as one: a contact between them is internal.
  bool WeldedTogether(int a, int b) const {
    return connectors_ != nullptr && !connectors_->welds().empty() && a >= 0 && b >= 0 &&
           connectors_->Welded(a, b);
  }

  // The impulses, kept to warm-start the next step.
  void KeepImpulses() {
    for (size_t j = 0; j < joint_dof_.size(); ++j)
      motor_impulse_[j] = solver_.Motor(static_cast<int>(j)).impulse;
    for (size_t c = 0; c < contacts_.size(); ++c) {
      btManifoldPoint& point = *contacts_[c].point;
      const int row = static_cast<int>(c);
      point.m_appliedImpulse = static_cast<btScalar>(solver_.ContactRow(row, 0).impulse);
      point.m_appliedImpulseLateral1 = static_cast<btScalar>(solver_.ContactRow(row, 1).impulse);
      point.m_appliedImpulseLateral2 = static_cast<btScalar>(solver_.ContactRow(row, 2).impulse);
    }
  }

  // One substep of h from start_ (the velocity, root-body coordinates,
  // which it moves on), on the step's M, bias forces f and rows:
  // symplectic Euler, (M + h D) q̇* = M q̇ + h f, as
  // q̇* = q̇ + (M + h D)⁻¹ h (f − D q̇), then the rows solved at their
  // distances now, then the positions.
  void Substep(double h) {
    Eigen::VectorXd velocity = h * forces_;
    if (config_.motor.model == MotorModel::kDcServo) {
      for (int dof : joint_dof_)
        velocity(dof) -= h * ServoDamping() * start_(dof);
    }
    factor_.Solve(&velocity);
    velocity += start_;

    for (size_t j = 0; j < joint_dof_.size(); ++j) {
      SolverRow& row = solver_.Motor(static_cast<int>(j));
      row.free_velocity = velocity(joint_dof_[j]);
      row.target = motor_target_[j];
    }
    lowered_ = velocity;
    factor_.LowerMultiply(&lowered_);
    if (config_.restitution > 0) {
      lowered_start_ = start_;
      factor_.LowerMultiply(&lowered_start_);
    }
    if (connectors_ != nullptr)
      SetWeldTargets(h);
    for (size_t c = 0; c < contacts_.size(); ++c) {
      const int contact = static_cast<int>(c);
      for (int k = 0; k < 3; ++k) {
        SolverRow& row = solver_.ContactRow(contact, k);
        row.free_velocity = RowSolver::Velocity(row, lowered_);
      }
      SolverRow& normal_row = solver_.ContactRow(contact, 0);
      // The distance now: the collision's, less how far the two points
      // have closed along the normal since.
      const double distance = contacts_[c].distance + (Gap(contacts_[c]) - contacts_[c].gap);
      // Speculative while apart: it may close the gap this substep, no
      // more. A bouncing contact (restitution e) leaves at e times the
      // speed it came in with at the substep's start.
      normal_row.target = distance > 0 ? -distance / h : 0.0;
      if (config_.restitution > 0) {
        const double approach = RowSolver::Velocity(normal_row, lowered_start_);
        if (approach < 0)
          normal_row.target = std::max(normal_row.target, -config_.restitution * approach);
      }
      normal_row.push_target = distance < 0 ? -distance * kPenetrationErp / h : 0.0;
    }

    solver_.Solve(config_.solver_iterations, &velocity);
    solver_.Push(&push_);
    start_ = velocity;
    velocity_map_.ToState(velocity, &tree_.Velocity());
    velocity_map_.ToState(velocity + push_, &moving_);
    tree_.Integrate(h, moving_);
  }

  // How far a contact's point on a lies beyond its point on b along the
  // normal, at the current poses (the ground's point stays where it was).
  double Gap(const ContactPoint& contact) const {
    const Eigen::Vector3d on_a =
        contact.a >= 0 ? Eigen::Vector3d(tree_.Pose(contact.a) * contact.local_a) : contact.local_a;
    const Eigen::Vector3d on_b =
        contact.b >= 0 ? Eigen::Vector3d(tree_.Pose(contact.b) * contact.local_b) : contact.local_b;
    return (on_a - on_b).dot(contact.normal);
  }

  // A DC servo's back-EMF damping, T / ω₀ (N·m·s/rad).
  double ServoDamping() const {
    return config_.motor_max_torque_nm / config_.motor.no_load_speed_rad_s;
  }

  // Body b's coordinates as the solver takes a row's: its Dofs(), which
  // are ascending, in descending order (AddPaths makes them with the bodies).
  const std::vector<int>& Path(int body) const { return paths_[static_cast<size_t>(body)]; }
  void AddPaths() {
    for (int b = static_cast<int>(paths_.size()); b < tree_.BodyCount(); ++b)
      paths_.emplace_back(tree_.Dofs(b).rbegin(), tree_.Dofs(b).rend());
  }
  // The coordinates of a row over two bodies: the union of their paths.
  static void Support(const std::vector<int>& first, const std::vector<int>& second,
                      std::vector<int>* support) {
    support->resize(first.size() + second.size());
    const auto end = std::set_union(first.begin(), first.end(), second.begin(), second.end(),
                                    support->begin(), std::greater<int>());
    support->erase(end, support->end());
  }
  // A row on `support`, its y taken from column `column` of row_scratch_,
  // which is left zero there.
  void TakeRow(const std::vector<int>& support, int column, SolverRow* row) {
    row->support = support;
    row->y.resize(support.size());
    for (size_t k = 0; k < support.size(); ++k) {
      row->y[k] = row_scratch_(support[k], column);
      row_scratch_(support[k], column) = 0;
    }
  }

  // What a body's contact rows need, once per step for each body in
  // contact: Y = L⁻ᵀ J_bᵀ (a row per coordinate of Dofs(b), a column per
  // twist component).
  struct BodyTerms {
    long step = -1;
    Eigen::Matrix<double, Eigen::Dynamic, 6> y;
  };
  const BodyTerms& Terms(int body) {
    if (terms_.size() <= static_cast<size_t>(body))
      terms_.resize(static_cast<size_t>(body) + 1);
    BodyTerms& terms = terms_[static_cast<size_t>(body)];
    if (terms.step == step_)
      return terms;
    terms.step = step_;
    const std::vector<int>& dofs = tree_.Dofs(body);
    const Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian = tree_.Jacobian(body);
    for (size_t i = 0; i < dofs.size(); ++i)
      body_scratch_.row(dofs[i]) = jacobian.col(static_cast<Eigen::Index>(i)).transpose();
    factor_.TransposeSolve(Path(body), &body_scratch_);
    terms.y.resize(static_cast<Eigen::Index>(dofs.size()), 6);
    for (size_t i = 0; i < dofs.size(); ++i) {
      terms.y.row(static_cast<Eigen::Index>(i)) = body_scratch_.row(dofs[i]);
      body_scratch_.row(dofs[i]).setZero();
    }
    return terms;
  }

  // Adds factor · (body b's share of a contact's three rows at `point`,
  // one per column of `directions`) to the columns of row_scratch_ (y).
  void AddContactRows(int body, const Eigen::Vector3d& point, const Eigen::Matrix3d& directions,
                      double factor) {
    Eigen::Matrix<double, 6, 3> weights;
    weights << directions, Eigen::Matrix3d::Zero();
    AddTwistRows(body, point, weights, factor);
  }
  // Adds factor · (body b's share of three rows, each column of `weights`
  // the row's weights on the linear velocity at `point` over the angular
  // velocity: wᵀ (v + ω × r, ω)) to the columns of row_scratch_ (y). Over
  // the body's twist V (its centre's velocity over ω) that is
  // (w_v, w_ω + r × w_v)ᵀ V.
  void AddTwistRows(int body, const Eigen::Vector3d& point,
                    const Eigen::Matrix<double, 6, 3>& weights, double factor) {
    const BodyTerms& terms = Terms(body);
    Eigen::Matrix<double, 6, 3> twist;
    twist.topRows<3>() = factor * weights.topRows<3>();
    const Eigen::Vector3d r = point - tree_.Pose(body).translation();
    for (int c = 0; c < 3; ++c)
      twist.block<3, 1>(3, c) =
          factor * (weights.block<3, 1>(3, c) + r.cross(weights.block<3, 1>(0, c)));
    const std::vector<int>& dofs = tree_.Dofs(body);
    for (size_t i = 0; i < dofs.size(); ++i)
      row_scratch_.row(dofs[i]) += terms.y.row(static_cast<Eigen::Index>(i)) * twist;
  }
  static inline const std::vector<int> kNoDofs;

  // Two tangents of a unit normal that depend on the normal alone, so that
  // a contact's friction impulses carry over from step to step.
  static void TangentBasis(const Eigen::Vector3d& n, Eigen::Vector3d* t1, Eigen::Vector3d* t2) {
    const btVector3 normal(static_cast<btScalar>(n.x()), static_cast<btScalar>(n.y()),
                           static_cast<btScalar>(n.z()));
    btVector3 a, b;
    btPlaneSpace1(normal, a, b);
    *t1 = ToEigen(a).normalized();
    *t2 = n.cross(*t1).normalized();
  }

  SimConfig config_;
  btDefaultCollisionConfiguration collision_config_;
  btCollisionDispatcher dispatcher_;
  btStaticPlaneShape ground_shape_{btVector3(0, 0, 1), 0};
  std::unique_ptr<btRigidBody> ground_;
  Eigen::Vector3d gravity_;
  CreatureBodies bodies_info_;
  ArticulatedTree tree_;
  std::vector<int> body_of_group_;
  std::vector<int> joint_dof_;   // by joint
  std::vector<int> joint_body_;  // by joint: the body its dof turns
  std::vector<double> motor_target_;
  std::vector<double> motor_impulse_;  // each motor row's at the end of the last step
  std::vector<std::unique_ptr<btCollisionObject>> objects_;  // by group
  std::unique_ptr<GroundContacts> ground_contacts_;
  std::unique_ptr<SelfCollision> self_collision_;
  struct AddedBox {
    Eigen::Vector3d size;
    std::unique_ptr<btConvexHullShape> shape;
    std::unique_ptr<btCollisionObject> object;
    int body = 0;
  };
  std::vector<AddedBox> boxes_;
  // Per step.
  Eigen::VectorXd start_;  // the substep's start velocity, root-body coordinates
  ArticulatedTree::VelocityMap velocity_map_;  // the step's start's
  Eigen::VectorXd moving_;  // the velocity the positions move at, state coordinates
  Eigen::MatrixXd mass_;
  Eigen::VectorXd forces_;
  TreeFactor factor_;
  // A contact's three rows' y while they are built (columns); zero
  // between contacts.
  Eigen::Matrix<double, Eigen::Dynamic, 3> row_scratch_;
  Eigen::Matrix<double, Eigen::Dynamic, 6> body_scratch_;  // zero between bodies
  std::vector<int> support_;                               // the row being built's
  std::vector<BodyTerms> terms_;                           // by body
  std::vector<std::vector<int>> paths_;                    // by body (Path)
  long step_ = 0;                           // the BodyTerms cache's: steps linearised
  long steps_ = 0;                          // Step() calls, the connectors' events'
  std::unique_ptr<Connectors> connectors_;  // SimConfig::connectors; null when off
  double world_mass_ = 0;  // every body's, boxes included: the warm-start cap's scale
  RowSolver solver_;
  std::vector<ContactPoint> contacts_;
  Eigen::VectorXd lowered_, lowered_start_;  // L q̇*, L q̇ (rows' J v as yᵀ (L v))
  Eigen::VectorXd push_;
};

}  // namespace

std::unique_ptr<CreatureWorld> BuildArticulatedWorld(const CreatureLayout& layout,
                                                     const SimConfig& config,
                                                     const GroundSurface* ground) {
  return std::make_unique<ArticulatedWorld>(layout, config, ground);
}

namespace {
const bool kRegistered = RegisterWorld(ArticulatedSpec::kKind, BuildArticulatedWorld);
}  // namespace

}  // namespace molecube::sim
