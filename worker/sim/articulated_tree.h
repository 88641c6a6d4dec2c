// Rigid bodies in reduced coordinates: trees of bodies joined by revolute
// joints, each tree's root free in space. The state is the generalized
// position (each root's pose, each joint's angle) and velocity (each tree's
// centre-of-mass velocity and its root's angular velocity, world axes, then
// one rate per joint), so a hinge cannot come apart and no solver row
// holds it together. With the tree's centre of mass as the coordinate
// (rather than the root body's), linear momentum is a coordinate times the
// mass: the joints' motion cannot change it, at any step (with the root
// body's, a random creature in zero gravity drifted by 2-4% of its parts'
// momentum).
//
// The equations are solved in root-body coordinates, the same but for each
// root's linear velocity, which is its own body's: there a body's twist
// depends only on its root's 6 coordinates and its ancestors' joints, so
// its Jacobian, the rows of its contacts and its share of M are sparse.
// SolveVelocity and StateVelocity convert between the two at the current
// positions, and the bias forces carry the centre's term that makes the
// solve's answer the centre-of-mass coordinates' own. The joint-space equations of motion are
//   M(q) q̈ = Σ_b J_bᵀ (F_b − 𝕄_b J̇_b q̇ − ω_b × I_b ω_b) + τ,
// with J_b the body's world twist Jacobian, built recursively from the root
// (a body's twist depends only on its root's and its ancestors' joints).
// Plain linear algebra, no Bullet: articulated_world.cc adds the contacts.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace molecube::sim {

class ArticulatedTree {
 public:
  // A free body (a new tree's root) at `pose` (its centre of mass and
  // principal axes, world), at rest; returns its index. Its 6 velocity
  // coordinates are appended to the generalized velocity.
  int AddRoot(double mass, const Eigen::Vector3d& principal_inertia, const Eigen::Isometry3d& pose);
  // A body joined to `parent` by a revolute joint through `anchor` about
  // `axis` (unit; both world, at the current poses), at `pose` (as above);
  // the joint's angle is 0 there. Its velocity coordinate is
  // sign · (ω_child − ω_parent) · axis. Returns the body's index.
  int AddChild(int parent, double mass, const Eigen::Vector3d& principal_inertia,
               const Eigen::Isometry3d& pose, const Eigen::Vector3d& anchor,
               const Eigen::Vector3d& axis, double sign);

  int BodyCount() const { return static_cast<int>(bodies_.size()); }
  int DofCount() const { return static_cast<int>(velocity_.size()); }
  // The velocity coordinate of body b's joint to its parent (-1 for a root),
  // or the first of a root's 6.
  int Dof(int body) const { return bodies_[static_cast<size_t>(body)].dof; }
  // The coordinates body b's twist depends on in root-body coordinates: its
  // root's 6, then its ancestors' joints (its Jacobian is 0 elsewhere).
  const std::vector<int>& Dofs(int body) const { return bodies_[static_cast<size_t>(body)].dofs; }
  // Each coordinate's parent in root-body coordinates (the one before it on
  // its way to the root, -1 for a root's first): the pattern of the mass
  // matrix (tree_factor.h).
  const std::vector<int>& DofParents() const { return dof_parent_; }

  // The generalized velocity (q̇), centre-of-mass coordinates: the state.
  // After changing it, call Update().
  Eigen::VectorXd& Velocity() { return velocity_; }
  const Eigen::VectorXd& Velocity() const { return velocity_; }
  // A joint's angle, by its velocity coordinate.
  double Angle(int dof) const { return angle_[static_cast<size_t>(dof)]; }

  // Poses, twists, Jacobians and velocity-product accelerations of every
  // body from the generalized position and velocity.
  void Update();

  // The state's velocity in root-body coordinates, and back (at the
  // current positions).
  void SolveVelocity(Eigen::VectorXd* solve) const;
  void StateVelocity(const Eigen::VectorXd& solve, Eigen::VectorXd* state) const;
  // StateVelocity's map at the positions it was taken at, kept to convert
  // with after they have moved. A velocity change M⁻¹ Jᵀ λ of internal
  // forces, M and J taken there, leaves every tree's linear momentum
  // exactly alone only through that map: the centre of mass's Jacobian is
  // the one M was made with.
  class VelocityMap {
   public:
    void ToState(const Eigen::VectorXd& solve, Eigen::VectorXd* state) const;

   private:
    friend class ArticulatedTree;
    std::vector<int> root_dofs_;
    std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> centres_;  // by root, as root_dofs_
  };
  void CurrentVelocityMap(VelocityMap* map) const;

  // In root-body coordinates from here to Jacobian.
  // M(q) (DofCount() square).
  void MassMatrix(Eigen::MatrixXd* mass) const;
  // Σ_b J_bᵀ (m_b g, −ω_b × I_b ω_b) − Σ_b J_bᵀ 𝕄_b J̇_b q̇: gravity, the
  // gyroscopic torques and the velocity-product terms, in joint space.
  void BiasForces(const Eigen::Vector3d& gravity, Eigen::VectorXd* forces) const;
  // Body b's twist Jacobian: its centre of mass's velocity over its angular
  // velocity (world), one column per coordinate of Dofs(b).
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& Jacobian(int body) const {
    return bodies_[static_cast<size_t>(body)].jacobian;
  }
  // Moves the positions on by dt at the generalized velocity `velocity`
  // (state coordinates; symplectic Euler: the velocity the step ends
  // with), then Update().
  void Integrate(double dt, const Eigen::VectorXd& velocity);

  double Mass(int body) const { return bodies_[static_cast<size_t>(body)].mass; }
  const Eigen::Isometry3d& Pose(int body) const { return bodies_[static_cast<size_t>(body)].pose; }
  const Eigen::Vector3d& LinearVelocity(int body) const {
    return bodies_[static_cast<size_t>(body)].v;
  }
  const Eigen::Vector3d& AngularVelocity(int body) const {
    return bodies_[static_cast<size_t>(body)].w;
  }

 private:
  struct Body {
    double mass = 0;
    Eigen::Vector3d inertia = Eigen::Vector3d::Zero();  // principal, body frame
    int parent = -1;
    int root = 0;  // its tree's root body
    int dof = 0;
    double sign = 1;
    Eigen::Vector3d anchor = Eigen::Vector3d::Zero();        // joint pivot, parent's frame
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();         // unit, parent's frame
    Eigen::Isometry3d rest = Eigen::Isometry3d::Identity();  // frame in parent's, angle 0
    // State, from Update().
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
    std::vector<int> dofs;  // the coordinates its twist depends on: its root's 6, then joints
    Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;       // linear over angular, columns as dofs
    Eigen::Vector3d bias_linear = Eigen::Vector3d::Zero();   // J̇ q̇, linear part
    Eigen::Vector3d bias_angular = Eigen::Vector3d::Zero();  // and angular part
  };
  // The tree of `root` in centre-of-mass coordinates: its centre's
  // Jacobian, each body's velocity and velocity-product acceleration.
  void ToCentreOfMass(int root);
  // The tree's centre of mass (world) at the current poses.
  Eigen::Vector3d TreeCentre(int root) const;

  struct Tree {                                       // by root body; unused for the others
    Eigen::Matrix<double, 3, Eigen::Dynamic> centre;  // J_centre, 0 on the linear coordinate
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();  // J_centre q̇: v_centre − v_root
  };
  std::vector<Body> bodies_;
  std::vector<Tree> trees_;
  Eigen::VectorXd velocity_;
  std::vector<double> angle_;  // by velocity coordinate; unused for roots'
  std::vector<int> dof_parent_;
};

}  // namespace molecube::sim
