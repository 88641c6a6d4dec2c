// The rigid-group world's constraint solver: Bullet's sequential impulses
// (its row setup, its bodies), changed where Bullet 3.24 does not converge
// on a tree of hinged bodies resting on the ground (docs/simulation.md has
// the measurements):
// - Every row starts from the impulse it ended the last step with. Bullet
//   starts joint and friction rows at 0 every step and contacts at 85% of
//   their last impulse, so its iterations must rebuild a whole tree's
//   gravity load each step: joints stretch, still creatures creep, and a
//   block slides down a slope it should stand on.
// - The rows that hold the hinges together are solved exactly, all at once
//   (joint_system.h), in the last iteration and in the push pass; the
//   motors, contacts and friction by sequential impulses.
// - A joint's position error is corrected apart from its velocity (split
//   impulse: a push velocity that moves the bodies without giving them
//   momentum), so the warm-started impulse holds only the load and does not
//   feed the correction back in as motion. Contacts that penetrate do the
//   same.
// - Friction has two directions per contact, fixed to the contact normal,
//   and their impulse is clamped to the Coulomb cone |f| <= mu * N (Bullet
//   clamps each direction on its own: a box, up to sqrt(2) mu along its
//   diagonals, and a direction that follows the sliding velocity).
// The inner loop is inline, in SSE2 (solver_rows.h): Debian builds Bullet
// without its SIMD path. Configure() sets the modes it solves; it refuses
// any other.
#pragma once

#include <vector>

#include <btBulletDynamicsCommon.h>

#include "common/sim_config.h"
#include "worker/sim/joint_system.h"

namespace molecube::sim {

class CreatureSolver final : public btSequentialImpulseConstraintSolver {
 public:
  // The solver settings this solver is written for, from the config.
  static void Configure(const SimConfig& config, btContactSolverInfo* info);
  // The DC_SERVO motor model (MotorSpec): each hinge's motor row then joins
  // the exact joint solve, within its torque-speed line. Without this call
  // the motor rows are Bullet's velocity rows, clamped to their impulse.
  void UseDcServos(double no_load_speed_rad_s) { no_load_speed_ = no_load_speed_rad_s; }

 protected:
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int body_count,
                                        btPersistentManifold** manifolds, int manifold_count,
                                        btTypedConstraint** constraints, int constraint_count,
                                        const btContactSolverInfo& info,
                                        btIDebugDraw* debug) override;
  void solveGroupCacheFriendlySplitImpulseIterations(
      btCollisionObject** bodies, int body_count, btPersistentManifold** manifolds,
      int manifold_count, btTypedConstraint** constraints, int constraint_count,
      const btContactSolverInfo& info, btIDebugDraw* debug) override;
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int body_count,
                                btPersistentManifold** manifolds, int manifold_count,
                                btTypedConstraint** constraints, int constraint_count,
                                const btContactSolverInfo& info, btIDebugDraw* debug) override;
  btScalar solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int body_count,
                                         const btContactSolverInfo& info) override;

 private:
  // One sequential pass over the contacts, then their friction; raises
  // *residual to the largest change of impulse, squared.
  void SolveContacts(btScalar* residual);

  JointSystem joints_;
  bool exact_joints_ = false;     // joints_ holds this step's rows
  double no_load_speed_ = 0;      // > 0: DC_SERVO motors
  std::vector<MotorRow> motors_;  // this step's, with DC_SERVO
  // Each joint row's impulse at the end of the last step, and the
  // constraint it belonged to (a hinge makes the same rows every step).
  std::vector<btScalar> joint_impulse_;
  std::vector<const void*> joint_of_row_;
};

}  // namespace molecube::sim
