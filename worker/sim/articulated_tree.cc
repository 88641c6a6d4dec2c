#include "worker/sim/articulated_tree.h"

#include <stdexcept>

namespace molecube::sim {

namespace {

Eigen::Matrix3d WorldInertia(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& principal) {
  return rotation * principal.asDiagonal() * rotation.transpose();
}

}  // namespace

int ArticulatedTree::AddRoot(double mass, const Eigen::Vector3d& principal_inertia,
                             const Eigen::Isometry3d& pose) {
  Body& body = bodies_.emplace_back();
  body.mass = mass;
  body.inertia = principal_inertia;
  body.dof = DofCount();
  body.root = BodyCount() - 1;
  body.pose = pose;
  trees_.resize(bodies_.size());
  for (int k = 0; k < 6; ++k) {
    body.dofs.push_back(body.dof + k);
    dof_parent_.push_back(k == 0 ? -1 : body.dof + k - 1);
  }
  velocity_.conservativeResize(DofCount() + 6);
  velocity_.tail<6>().setZero();
  angle_.resize(static_cast<size_t>(DofCount()), 0.0);
  Update();
  return BodyCount() - 1;
}

int ArticulatedTree::AddChild(int parent, double mass, const Eigen::Vector3d& principal_inertia,
                              const Eigen::Isometry3d& pose, const Eigen::Vector3d& anchor,
                              const Eigen::Vector3d& axis, double sign) {
  if (parent < 0 || parent >= BodyCount())
    throw std::invalid_argument("ArticulatedTree::AddChild: no such parent");
  const Eigen::Isometry3d parent_pose = bodies_[static_cast<size_t>(parent)].pose;
  Body body;
  body.mass = mass;
  body.inertia = principal_inertia;
  body.parent = parent;
  body.root = bodies_[static_cast<size_t>(parent)].root;
  body.dof = DofCount();
  body.sign = sign;
  body.anchor = parent_pose.inverse() * anchor;
  body.axis = (parent_pose.linear().transpose() * axis).normalized();
  body.rest = parent_pose.inverse() * pose;
  body.dofs = bodies_[static_cast<size_t>(parent)].dofs;
  dof_parent_.push_back(body.dofs.back());
  body.dofs.push_back(body.dof);
  bodies_.push_back(std::move(body));
  trees_.resize(bodies_.size());
  velocity_.conservativeResize(DofCount() + 1);
  velocity_(DofCount() - 1) = 0;
  angle_.resize(static_cast<size_t>(DofCount()), 0.0);
  Update();
  return BodyCount() - 1;
}

void ArticulatedTree::Update() {
  // Parents come before their children (AddChild needs the parent). The
  // pass below is in root-body coordinates (the root's linear coordinate
  // read as its own velocity); ToCentreOfMass then corrects the velocities
  // and the velocity-product accelerations.
  for (Body& body : bodies_) {
    const int k = static_cast<int>(body.dofs.size());
    body.jacobian.setZero(6, k);
    if (body.parent < 0) {
      body.v = velocity_.segment<3>(body.dof);
      body.w = velocity_.segment<3>(body.dof + 3);
      body.jacobian.block<3, 3>(0, 0).setIdentity();
      body.jacobian.block<3, 3>(3, 3).setIdentity();
      body.bias_linear.setZero();
      body.bias_angular.setZero();
      continue;
    }
    const Body& parent = bodies_[static_cast<size_t>(body.parent)];
    const double angle = angle_[static_cast<size_t>(body.dof)];
    const double rate = body.sign * velocity_(body.dof);
    const Eigen::Isometry3d turn = Eigen::Translation3d(body.anchor) *
                                   Eigen::AngleAxisd(body.sign * angle, body.axis) *
                                   Eigen::Translation3d(-body.anchor);
    body.pose = parent.pose * turn * body.rest;

    const Eigen::Vector3d x_p = parent.pose.translation();
    const Eigen::Vector3d x_c = body.pose.translation();
    const Eigen::Vector3d u = parent.pose.linear() * body.axis;
    const Eigen::Vector3d r = parent.pose * body.anchor;
    const Eigen::Vector3d d = x_c - x_p;
    const Eigen::Vector3d e = x_c - r;
    body.w = parent.w + rate * u;
    body.v = parent.v + parent.w.cross(d) + rate * u.cross(e);

    // Columns of the parent's dofs: the same angular part; the linear part
    // moved from the parent's centre to this one (v + ω × d). Then its own.
    const int kp = k - 1;
    for (int c = 0; c < kp; ++c) {
      const Eigen::Vector3d lin = parent.jacobian.block<3, 1>(0, c);
      const Eigen::Vector3d ang = parent.jacobian.block<3, 1>(3, c);
      body.jacobian.block<3, 1>(0, c) = lin + ang.cross(d);
      body.jacobian.block<3, 1>(3, c) = ang;
    }
    body.jacobian.block<3, 1>(0, kp) = body.sign * u.cross(e);
    body.jacobian.block<3, 1>(3, kp) = body.sign * u;

    // Velocity-product accelerations (the accelerations at q̈ = 0): the
    // derivative of the twist recursion above with the axis turning with
    // the parent and the pivot moving with it.
    const Eigen::Vector3d u_dot = parent.w.cross(u);
    const Eigen::Vector3d v_pivot = parent.v + parent.w.cross(r - x_p);
    body.bias_angular = parent.bias_angular + rate * u_dot;
    body.bias_linear = parent.bias_linear + parent.bias_angular.cross(d) +
                       parent.w.cross(body.v - parent.v) +
                       rate * (u_dot.cross(e) + u.cross(body.v - v_pivot));
  }
  for (size_t b = 0; b < bodies_.size(); ++b)
    if (bodies_[b].parent < 0)
      ToCentreOfMass(static_cast<int>(b));
}

Eigen::Vector3d ArticulatedTree::TreeCentre(int root) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0;
  for (const Body& body : bodies_) {
    if (body.root != root)
      continue;
    sum += body.mass * body.pose.translation();
    mass += body.mass;
  }
  return sum / mass;
}

void ArticulatedTree::ToCentreOfMass(int root) {
  Tree& tree = trees_[static_cast<size_t>(root)];
  const int first = bodies_[static_cast<size_t>(root)].dof;
  // The centre of mass's Jacobian in root-body coordinates (its columns for
  // the linear coordinate are the identity: every body's are) and its
  // velocity-product acceleration.
  tree.centre.setZero(3, DofCount());
  Eigen::Vector3d centre_bias = Eigen::Vector3d::Zero();
  double mass = 0;
  for (const Body& body : bodies_) {
    if (body.root != root)
      continue;
    for (size_t i = 0; i < body.dofs.size(); ++i)
      tree.centre.col(body.dofs[i]) +=
          body.mass * body.jacobian.block<3, 1>(0, static_cast<Eigen::Index>(i));
    centre_bias += body.mass * body.bias_linear;
    mass += body.mass;
  }
  tree.centre /= mass;
  centre_bias /= mass;
  tree.centre.middleCols<3>(first).setZero();  // kept out of the shift below
  // The root body's velocity is v_centre − J_centre q̇ (over the other
  // coordinates); the pass above took v_centre for it.
  tree.shift = tree.centre * velocity_;
  for (Body& body : bodies_) {
    if (body.root != root)
      continue;
    body.v -= tree.shift;
    // With the centre's velocity a coordinate, its velocity-product
    // acceleration is 0, and every body's is the difference.
    body.bias_linear -= centre_bias;
  }
}

void ArticulatedTree::SolveVelocity(Eigen::VectorXd* solve) const {
  *solve = velocity_;
  for (size_t b = 0; b < bodies_.size(); ++b)
    if (bodies_[b].parent < 0)
      solve->segment<3>(bodies_[b].dof) -= trees_[b].shift;
}

void ArticulatedTree::StateVelocity(const Eigen::VectorXd& solve, Eigen::VectorXd* state) const {
  VelocityMap map;
  CurrentVelocityMap(&map);
  map.ToState(solve, state);
}

void ArticulatedTree::CurrentVelocityMap(VelocityMap* map) const {
  map->root_dofs_.clear();
  size_t roots = 0;
  for (size_t b = 0; b < bodies_.size(); ++b) {
    if (bodies_[b].parent >= 0)
      continue;
    map->root_dofs_.push_back(bodies_[b].dof);
    if (map->centres_.size() <= roots)
      map->centres_.emplace_back();
    map->centres_[roots++] = trees_[b].centre;
  }
}

void ArticulatedTree::VelocityMap::ToState(const Eigen::VectorXd& solve,
                                           Eigen::VectorXd* state) const {
  *state = solve;
  for (size_t r = 0; r < root_dofs_.size(); ++r)
    state->segment<3>(root_dofs_[r]) += centres_[r] * solve;
}

void ArticulatedTree::MassMatrix(Eigen::MatrixXd* mass) const {
  mass->setZero(DofCount(), DofCount());
  for (const Body& body : bodies_) {
    const Eigen::Matrix3d inertia = WorldInertia(body.pose.linear(), body.inertia);
    const size_t k = body.dofs.size();
    // Σ J_iᵀ 𝕄 J_j over the body's pairs of coordinates, the lower triangle
    // (and its mirror): the coordinates are ancestors of one another.
    for (size_t i = 0; i < k; ++i) {
      const auto ci = static_cast<Eigen::Index>(i);
      const Eigen::Vector3d linear = body.mass * body.jacobian.block<3, 1>(0, ci);
      const Eigen::Vector3d angular = inertia * body.jacobian.block<3, 1>(3, ci);
      for (size_t j = 0; j <= i; ++j) {
        const auto cj = static_cast<Eigen::Index>(j);
        const double term = linear.dot(body.jacobian.block<3, 1>(0, cj)) +
                            angular.dot(body.jacobian.block<3, 1>(3, cj));
        (*mass)(body.dofs[i], body.dofs[j]) += term;
        if (j != i)
          (*mass)(body.dofs[j], body.dofs[i]) += term;
      }
    }
  }
}

void ArticulatedTree::BiasForces(const Eigen::Vector3d& gravity, Eigen::VectorXd* forces) const {
  forces->setZero(DofCount());
  for (const Body& body : bodies_) {
    const Eigen::Matrix3d inertia = WorldInertia(body.pose.linear(), body.inertia);
    const Eigen::Vector3d force = body.mass * (gravity - body.bias_linear);
    const Eigen::Vector3d torque = -body.w.cross(inertia * body.w) - inertia * body.bias_angular;
    for (size_t i = 0; i < body.dofs.size(); ++i) {
      const auto c = static_cast<Eigen::Index>(i);
      (*forces)(body.dofs[i]) +=
          force.dot(body.jacobian.block<3, 1>(0, c)) + torque.dot(body.jacobian.block<3, 1>(3, c));
    }
  }
}

void ArticulatedTree::Integrate(double dt, const Eigen::VectorXd& velocity) {
  std::vector<Eigen::Vector3d> centre_after;  // by root: where its tree's centre goes
  for (size_t b = 0; b < bodies_.size(); ++b) {
    const Body& body = bodies_[b];
    Eigen::Vector3d after = Eigen::Vector3d::Zero();
    if (body.parent < 0)
      after = TreeCentre(static_cast<int>(b)) + dt * velocity.segment<3>(body.dof);
    centre_after.push_back(after);
  }
  for (Body& body : bodies_) {
    if (body.parent < 0) {
      const Eigen::Vector3d w = velocity.segment<3>(body.dof + 3);
      const double turn = w.norm() * dt;
      Eigen::Matrix3d rotation = body.pose.linear();
      if (turn > 0)
        rotation = Eigen::AngleAxisd(turn, w.normalized()).toRotationMatrix() * rotation;
      // Re-orthonormalise through a quaternion: rounding would otherwise
      // accumulate into shear over thousands of steps.
      const Eigen::Quaterniond q(rotation);
      body.pose.linear() = q.normalized().toRotationMatrix();
    } else {
      angle_[static_cast<size_t>(body.dof)] += dt * velocity(body.dof);
    }
  }
  // The turned tree, then moved as a whole so that its centre of mass is
  // where its velocity coordinate takes it. Nothing else Update() computes
  // depends on where the tree is, only on its shape and velocities, so the
  // move is a translation of every pose.
  Update();
  for (size_t b = 0; b < bodies_.size(); ++b) {
    if (bodies_[b].parent >= 0)
      continue;
    const Eigen::Vector3d move = centre_after[b] - TreeCentre(static_cast<int>(b));
    for (Body& body : bodies_)
      if (body.root == static_cast<int>(b))
        body.pose.translation() += move;
  }
}

}  // namespace molecube::sim
