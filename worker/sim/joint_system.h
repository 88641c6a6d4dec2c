// The rows that hold a creature's hinges together, solved exactly: all of
// them at once, as one linear system K dλ = error with K = J M^-1 J^T.
// Gauss-Seidel on these rows converges in a number of iterations that
// grows with the length of the tree: a 30-module creature at rest kept
// 1.5-3 mm of joint drift and sagged with 20 iterations. CreatureSolver
// runs it in its last velocity iteration and in every push iteration; the
// motors, contacts and friction stay with the sequential impulses.
// K is sparse: two joints couple only when they share a body. Its blocks
// (one per joint, 5 rows for a hinge) are factored by a block Cholesky in
// an order where a joint comes after the joints beyond it in the tree, so
// the factor has (almost) no entries K does not: the pattern is found once,
// the numbers once a step. Used by CreatureSolver on Bullet's solver
// pools; one per world.
//
// With the DC_SERVO motor model each hinge's motor row joins its node
// (MotorSpec in common/sim_config.h): the motor then holds the commanded
// velocity exactly while its torque-speed line allows, and otherwise gives
// full voltage, a soft row towards +-w0 with compliance w0 / (T dt), so
// that the torque it applies is the DC line's at the step's end velocity
// (implicit: stable however small the inertia it drives). Which of the
// three a motor is in is found by an active set: solve, check each motor's
// impulse and end velocity against its line, switch the ones that broke
// it, solve again.
//
// The maths. m rows, row i with Jacobian J_i on its two bodies (J is m x 6b)
// and target b_i (Bullet's rhs / jacDiagABInv; the push solve has its own).
// One solve finds the impulses λ that bring the velocities v to the
// targets:
//   J (v + M^-1 J^T λ) = b   <=>   (K + C) λ = e,   K = J M^-1 J^T,   e = b - J v - C λ0
// with C the soft rows' compliance (a DC_SERVO motor at full voltage) and
// λ0 their impulse so far. K(i, j) is non-zero only when rows i and j
// share a body, so its blocks (one node per joint) follow the tree.
// Factor: K + C = L L^T by blocks, the joints eliminated leaves first, which
// on a tree adds no block to K's pattern (debug builds check it). Solve:
// L y = e forward, then L^T λ = y backward, per node, in place; λ is then
// applied to the bodies. tests/worker/joint_system_test.cc holds it to a
// dense LDLT of K over random trees.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <btBulletDynamicsCommon.h>

namespace molecube::sim {

// A DC_SERVO motor's row, as CreatureSolver finds it in the pool.
struct MotorRow {
  int row = 0;               // in the pool
  double command = 0;        // the commanded row velocity (rad/s)
  double start = 0;          // the row's velocity that Bullet's rhs is relative to
  double stall_impulse = 0;  // T dt
  double no_load_speed = 0;  // w0 (rad/s)
};

class JointSystem {
 public:
  // Takes the joint rows that have no limits (rhs: velocity part,
  // rhsPenetration: position part, as CreatureSolver splits them) and
  // factors their effective mass. Returns false when the rows are
  // degenerate; the caller then solves them one by one.
  // motors: the DC_SERVO motors' rows, which join the system; none for
  // the VELOCITY_ROW model, whose motor rows stay with the caller.
  bool Build(btAlignedObjectArray<btSolverConstraint>& rows,
             btAlignedObjectArray<btSolverBody>& bodies, const std::vector<MotorRow>& motors = {});
  // One exact correction of every row: of the velocities (push = false,
  // accumulating m_appliedImpulse) or of the push velocities (push = true,
  // m_appliedPushImpulse). Returns the largest change of impulse, squared.
  btScalar Solve(bool push);
  // Solve(false) with the motors' active set: solves, then switches each
  // motor whose impulse or end velocity broke its torque-speed line and
  // solves again, until none does (a few rounds at most).
  btScalar SolveWithMotors();
  // Whether row r of the pool is one of the system's.
  bool Holds(int r) const { return r < static_cast<int>(in_system_.size()) && in_system_[r]; }

 private:
  using Block = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
  struct Node {  // one joint: its rows in the pool, in elimination order
    std::vector<int> rows;
    int first = 0;             // its first row's index into sides_
    std::vector<int> below;    // nodes eliminated later that its factor column reaches (ascending)
    std::vector<Block> lower;  // L(below[k], this), as below
    Block diagonal;            // K(this, this), then its Cholesky factor
    Block k_diagonal;          // K(this, this), kept for a new factor
    std::vector<Block> k_lower;  // K(below[k], this)
  };
  // Build's stages. The rows that join the system (those that hold bodies
  // together, stiff, and the DC_SERVO motors'), analysed again when they
  // change; false when there is none.
  bool TakeRows(const std::vector<MotorRow>& motors);
  // Each row's Jacobian on its bodies and how its impulse moves them, then
  // K's blocks.
  void FillCoupling();
  // Each row's velocity and push targets.
  void SetTargets();
  // Where each motor's row sits in the system.
  void PlaceMotors(const std::vector<MotorRow>& motors);
  // The structure: nodes, their order and the factor's pattern, from the
  // rows' joints and bodies. Kept while the rows stay the same.
  void Analyse();
  // Whether the joints (each joint's rows, by its first) close a loop of
  // bodies.
  bool HasLoop(const std::vector<std::vector<int>>& joint_rows) const;
  // One side of a row: the body (-1 for the fixed ground), the row's
  // Jacobian on it, and how a unit impulse of the row moves it.
  struct Side {
    int body = -1;
    btVector3 linear, angular, moved_linear, moved_angular;
  };
  using RowSides = std::array<Side, 2>;
  void SideOf(int row, int side, Side* out) const;
  static double Coupling(const RowSides& a, const RowSides& b);  // K entry of two rows
  // Solve's stages: each row's velocity error (push: of the push
  // velocities) into rhs_; K x = rhs_ in place through the factor; the
  // impulses x applied, returning the largest squared.
  void VelocityErrors(bool push);
  void SolveFactored();
  btScalar ApplyImpulses(bool push);
  // Cholesky of K, with each row's compliance on the diagonal, into the
  // nodes' diagonal and lower blocks. False when K is not positive definite.
  bool Factor();
  // The motors' targets and compliances from their modes.
  void SetMotorRows();
  // Switches the motors whose last solve broke their line; whether any did.
  bool UpdateModes();
  // Takes back the impulses of the last Solve(false).
  void Undo();
  enum class Mode : char { kTrack, kFullForward, kFullReverse };
  struct Motor {
    MotorRow row;
    int system_row = 0;  // index into sides_, cfm_, ...
    int node = 0, slot = 0;
  };

  btAlignedObjectArray<btSolverConstraint>* rows_ = nullptr;
  btAlignedObjectArray<btSolverBody>* bodies_ = nullptr;
  std::vector<char> in_system_;                  // pool row -> in the system
  std::vector<int> holding_rows_;                // the pool rows in the system, as Analyse saw them
  std::vector<std::pair<int, int>> row_bodies_;  // their bodies, as Analyse saw them
  std::vector<Node> nodes_;                      // in elimination order
  std::vector<RowSides> sides_;                  // per system row, in node order
  std::vector<Vector> target_, push_target_, rhs_, cfm_;
  std::vector<Motor> motors_;
  std::vector<Mode> modes_;        // per motor, kept from step to step
  std::vector<Mode> saved_modes_;  // SolveWithMotors' modes before a switch
};

}  // namespace molecube::sim
