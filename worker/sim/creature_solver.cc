#include "worker/sim/creature_solver.h"

#include <stdexcept>

#include "worker/sim/solver_rows.h"

namespace molecube::sim {

namespace {

using rows::Apply;
using rows::RowVelocity;

// The modes solveSingleIteration below implements, and nothing else.
constexpr int kSolverMode = SOLVER_USE_WARMSTARTING | SOLVER_USE_2_FRICTION_DIRECTIONS |
                            SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION;

// Iterations of the position (push) pass. A position error is corrected
// over several steps anyway (ERP 0.2): 2 to 4 push iterations held still
// creatures as well as one per velocity iteration did, at 14% less work
// at 30 modules (docs/simulation.md).
constexpr int kPushIterations = 3;

// The impulse that meets the row's target velocity, before the limits.
// (Bullet declares the velocity getters non-const.)
inline btScalar UnclampedImpulse(btSolverBody& a, btSolverBody& b, const btSolverConstraint& row) {
  const btScalar velocity =
      RowVelocity(row, a.internalGetDeltaLinearVelocity(), a.internalGetDeltaAngularVelocity(),
                  b.internalGetDeltaLinearVelocity(), b.internalGetDeltaAngularVelocity());
  return row.m_rhs - btScalar(row.m_appliedImpulse) * row.m_cfm - velocity * row.m_jacDiagABInv;
}

// One row: its impulse, clamped to the row's limits, applied to both
// bodies. Joints and motors have both limits; contact normals only the
// lower one (they push, never pull). Returns the change of impulse.
template <bool kUpperLimit>
inline btScalar Resolve(btSolverBody& a, btSolverBody& b, const btSolverConstraint& row) {
  btScalar delta = UnclampedImpulse(a, b, row);
  const btScalar sum = btScalar(row.m_appliedImpulse) + delta;
  if (sum < row.m_lowerLimit) {
    delta = row.m_lowerLimit - row.m_appliedImpulse;
    row.m_appliedImpulse = row.m_lowerLimit;
  } else if (kUpperLimit && sum > row.m_upperLimit) {
    delta = row.m_upperLimit - row.m_appliedImpulse;
    row.m_appliedImpulse = row.m_upperLimit;
  } else {
    row.m_appliedImpulse = sum;
  }
  Apply(a, b, row, delta);
  return delta;
}

// The position pass of one row: the push impulse that removes its
// position error (m_rhsPenetration), on the push velocities, which move
// the bodies this step and are then forgotten.
inline void ResolvePush(btSolverBody& a, btSolverBody& b, btSolverConstraint& row) {
  const btScalar velocity =
      RowVelocity(row, a.internalGetPushVelocity(), a.internalGetTurnVelocity(),
                  b.internalGetPushVelocity(), b.internalGetTurnVelocity());
  btScalar delta = row.m_rhsPenetration - btScalar(row.m_appliedPushImpulse) * row.m_cfm -
                   velocity * row.m_jacDiagABInv;
  const btScalar sum = btScalar(row.m_appliedPushImpulse) + delta;
  if (sum < row.m_lowerLimit) {
    delta = row.m_lowerLimit - row.m_appliedPushImpulse;
    row.m_appliedPushImpulse = row.m_lowerLimit;
  } else {
    row.m_appliedPushImpulse = sum;
  }
  rows::ApplyPush(a, b, row, delta);
}

// Both friction rows of one contact, clamped together to the disc of
// radius mu * normal impulse. Both impulses are computed from the same
// velocities, then applied. Returns the larger change squared.
// A contact that sticks gets each row's own impulse. One that slides gets
// the impulse of one effective mass for both rows (the smaller), so that
// it opposes the sliding velocity itself: with each row's own mass the
// cone's edge is reached where mass x velocity points, off the velocity
// by the two masses' ratio, and a block slid sideways down a slope.
inline btScalar ResolveFriction(btSolverBody& a, btSolverBody& b, btSolverConstraint& first,
                                btSolverConstraint& second, btScalar normal_impulse) {
  const btScalar limit = first.m_friction * btMax(normal_impulse, btScalar(0));
  // A contact that pushes with nothing holds no friction: if it held none
  // before either, there is nothing to compute (it would clamp to 0).
  if (!(limit > 0) && first.m_appliedImpulse == 0 && second.m_appliedImpulse == 0)
    return 0;
  const btScalar delta_1 = UnclampedImpulse(a, b, first);
  const btScalar delta_2 = UnclampedImpulse(a, b, second);
  btScalar total_1 = btScalar(first.m_appliedImpulse) + delta_1;
  btScalar total_2 = btScalar(second.m_appliedImpulse) + delta_2;
  if (total_1 * total_1 + total_2 * total_2 > limit * limit) {
    const btScalar mass = btMin(first.m_jacDiagABInv, second.m_jacDiagABInv);
    total_1 = btScalar(first.m_appliedImpulse) + delta_1 * (mass / first.m_jacDiagABInv);
    total_2 = btScalar(second.m_appliedImpulse) + delta_2 * (mass / second.m_jacDiagABInv);
    const btScalar length2 = total_1 * total_1 + total_2 * total_2;
    if (length2 > limit * limit) {
      const btScalar scale = limit > 0 ? limit / btSqrt(length2) : btScalar(0);
      total_1 *= scale;
      total_2 *= scale;
    }
  }
  const btScalar change_1 = total_1 - first.m_appliedImpulse;
  const btScalar change_2 = total_2 - second.m_appliedImpulse;
  first.m_appliedImpulse = total_1;
  second.m_appliedImpulse = total_2;
  Apply(a, b, first, change_1);
  Apply(a, b, second, change_2);
  return btMax(change_1 * change_1, change_2 * change_2);
}

}  // namespace

void CreatureSolver::Configure(const SimConfig& config, btContactSolverInfo* info) {
  info->m_timeStep = static_cast<btScalar>(config.PhysicsStepS());
  info->m_numIterations = config.solver_iterations;
  info->m_solverMode = kSolverMode;
  info->m_warmstartingFactor = 1;
  // Position errors of joints and of penetrating contacts go to the push
  // pass (solveGroupCacheFriendlySplitImpulseIterations), in full.
  info->m_splitImpulse = 1;
  info->m_splitImpulsePenetrationThreshold = 0;
  info->m_splitImpulseTurnErp = 1;
}

btScalar CreatureSolver::solveGroupCacheFriendlySetup(
    btCollisionObject** bodies, int body_count, btPersistentManifold** manifolds,
    int manifold_count, btTypedConstraint** constraints, int constraint_count,
    const btContactSolverInfo& info, btIDebugDraw* debug) {
  if (info.m_solverMode != kSolverMode || !info.m_splitImpulse) {
    throw std::logic_error("CreatureSolver: solver info not set by CreatureSolver::Configure");
  }
  btSequentialImpulseConstraintSolver::solveGroupCacheFriendlySetup(
      bodies, body_count, manifolds, manifold_count, constraints, constraint_count, info, debug);

  // Joints: Bullet made rhs = (position error + velocity error) * 1/mass
  // and applied impulse 0. Split the position error off into the push
  // pass, and start from the last step's impulse.
  const int joint_rows = m_tmpSolverNonContactConstraintPool.size();
  const bool same_rows = static_cast<int>(joint_of_row_.size()) == joint_rows;
  motors_.clear();
  for (int r = 0; r < joint_rows; ++r) {
    btSolverConstraint& row = m_tmpSolverNonContactConstraintPool[r];
    btSolverBody& a = m_tmpSolverBodyPool[row.m_solverBodyIdA];
    btSolverBody& b = m_tmpSolverBodyPool[row.m_solverBodyIdB];
    const bool holding = rows::HoldsBodiesTogether(row);
    // The velocity part as Bullet's convertJoint computed it (damping 1):
    // only the holding rows and the DC servos' motor rows need it.
    const btScalar velocity = holding || no_load_speed_ > 0
                                  ? RowVelocity(row, a.m_linearVelocity + a.m_externalForceImpulse,
                                                a.m_angularVelocity + a.m_externalTorqueImpulse,
                                                b.m_linearVelocity + b.m_externalForceImpulse,
                                                b.m_angularVelocity + b.m_externalTorqueImpulse)
                                  : btScalar(0);
    if (holding) {  // only these carry a position error
      const btScalar velocity_impulse = -velocity * info.m_damping * row.m_jacDiagABInv;
      row.m_rhsPenetration = row.m_rhs - velocity_impulse;
      row.m_rhs = velocity_impulse;
    } else if (no_load_speed_ > 0) {
      // A hinge's motor row (the only other rows here), as a DC servo:
      // Bullet made rhs = (command - velocity) / K_ii and limits +-T dt.
      MotorRow& motor = motors_.emplace_back();
      motor.row = r;
      motor.start = velocity;
      motor.command = double(row.m_rhs) / double(row.m_jacDiagABInv) + double(velocity);
      motor.stall_impulse = row.m_upperLimit;
      motor.no_load_speed = no_load_speed_;
      // The sequential iterations before the exact solve keep to the line
      // at the step's start velocity (the exact solve, at its end).
      const double slope = motor.stall_impulse / motor.no_load_speed;
      row.m_lowerLimit = static_cast<btScalar>(-motor.stall_impulse - slope * velocity);
      row.m_upperLimit = static_cast<btScalar>(motor.stall_impulse - slope * velocity);
    }
    if (same_rows && joint_of_row_[r] == row.m_originalContactPoint) {
      const btScalar start = btMin(btMax(joint_impulse_[r], row.m_lowerLimit), row.m_upperLimit);
      row.m_appliedImpulse = start;
      Apply(a, b, row, start);
    }
  }

  exact_joints_ = joints_.Build(m_tmpSolverNonContactConstraintPool, m_tmpSolverBodyPool, motors_);

  // Friction: Bullet 3.24 starts both rows at 0, and a block on a slope
  // below its friction angle crept 15-30 mm in 10 s. The contact point
  // keeps their last impulses (writeBackContacts), in directions that
  // depend only on the normal, so they carry over like the normal's.
  for (int c = 0; c < m_tmpSolverContactConstraintPool.size(); ++c) {
    const btSolverConstraint& contact = m_tmpSolverContactConstraintPool[c];
    const auto* point = static_cast<const btManifoldPoint*>(contact.m_originalContactPoint);
    btSolverConstraint& first = m_tmpSolverContactFrictionConstraintPool[contact.m_frictionIndex];
    btSolverConstraint& second =
        m_tmpSolverContactFrictionConstraintPool[contact.m_frictionIndex + 1];
    btSolverBody& a = m_tmpSolverBodyPool[first.m_solverBodyIdA];
    btSolverBody& b = m_tmpSolverBodyPool[first.m_solverBodyIdB];
    first.m_appliedImpulse = point->m_appliedImpulseLateral1;
    second.m_appliedImpulse = point->m_appliedImpulseLateral2;
    Apply(a, b, first, first.m_appliedImpulse);
    Apply(a, b, second, second.m_appliedImpulse);
  }
  return 0;
}

void CreatureSolver::solveGroupCacheFriendlySplitImpulseIterations(
    btCollisionObject** /*bodies*/, int /*body_count*/, btPersistentManifold** /*manifolds*/,
    int /*manifold_count*/, btTypedConstraint** /*constraints*/, int /*constraint_count*/,
    const btContactSolverInfo& info, btIDebugDraw* /*debug*/) {
  for (int iteration = 0; iteration < btMin(kPushIterations, info.m_numIterations); ++iteration) {
    if (exact_joints_)
      joints_.Solve(/*push=*/true);
    for (int r = 0; r < m_tmpSolverNonContactConstraintPool.size(); ++r) {
      btSolverConstraint& row = m_tmpSolverNonContactConstraintPool[r];
      if (row.m_rhsPenetration != 0 && !(exact_joints_ && joints_.Holds(r))) {
        ResolvePush(m_tmpSolverBodyPool[row.m_solverBodyIdA],
                    m_tmpSolverBodyPool[row.m_solverBodyIdB], row);
      }
    }
    for (int c = 0; c < m_tmpSolverContactConstraintPool.size(); ++c) {
      btSolverConstraint& row = m_tmpSolverContactConstraintPool[c];
      if (row.m_rhsPenetration != 0) {
        ResolvePush(m_tmpSolverBodyPool[row.m_solverBodyIdA],
                    m_tmpSolverBodyPool[row.m_solverBodyIdB], row);
      }
    }
  }
}

btScalar CreatureSolver::solveSingleIteration(
    int iteration, btCollisionObject** /*bodies*/, int /*body_count*/,
    btPersistentManifold** /*manifolds*/, int /*manifold_count*/,
    btTypedConstraint** /*constraints*/, int /*constraint_count*/, const btContactSolverInfo& info,
    btIDebugDraw* /*debug*/) {
  btScalar residual = 0;
  auto solved = [&](btScalar delta) {
    residual = btMax(residual, delta * delta);
  };
  // Joint rows, then contacts, then friction, each in the order Bullet
  // made them. The joints' holding rows by sequential impulses like the
  // rest, but in the last iteration exactly (joint_system.h): the
  // velocities the step ends with keep every hinge together. (Exact in
  // every iteration held still creatures no better, at 1.25x the
  // instructions.)
  const bool exact_now = exact_joints_ && iteration == info.m_numIterations - 1;
  if (exact_now)
    residual = motors_.empty() ? joints_.Solve(/*push=*/false) : joints_.SolveWithMotors();
  for (int r = 0; r < m_tmpSolverNonContactConstraintPool.size(); ++r) {
    btSolverConstraint& row = m_tmpSolverNonContactConstraintPool[r];
    if (exact_now && joints_.Holds(r))
      continue;
    if (iteration < row.m_overrideNumSolverIterations) {
      solved(Resolve<true>(m_tmpSolverBodyPool[row.m_solverBodyIdA],
                           m_tmpSolverBodyPool[row.m_solverBodyIdB], row));
    }
  }
  if (iteration >= info.m_numIterations)
    return residual;
  SolveContacts(&residual);
  // Bullet stops early only once every row's change is exactly 0 (its
  // threshold is 0).
  return residual;
}

void CreatureSolver::SolveContacts(btScalar* residual) {
  for (int c = 0; c < m_tmpSolverContactConstraintPool.size(); ++c) {
    const btSolverConstraint& row = m_tmpSolverContactConstraintPool[c];
    const btScalar delta = Resolve<false>(m_tmpSolverBodyPool[row.m_solverBodyIdA],
                                          m_tmpSolverBodyPool[row.m_solverBodyIdB], row);
    *residual = btMax(*residual, delta * delta);
  }
  for (int c = 0; c < m_tmpSolverContactConstraintPool.size(); ++c) {
    const btSolverConstraint& contact = m_tmpSolverContactConstraintPool[c];
    btSolverConstraint& first = m_tmpSolverContactFrictionConstraintPool[contact.m_frictionIndex];
    btSolverConstraint& second =
        m_tmpSolverContactFrictionConstraintPool[contact.m_frictionIndex + 1];
    *residual = btMax(*residual, ResolveFriction(m_tmpSolverBodyPool[first.m_solverBodyIdA],
                                                 m_tmpSolverBodyPool[first.m_solverBodyIdB], first,
                                                 second, contact.m_appliedImpulse));
  }
}

btScalar CreatureSolver::solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int body_count,
                                                       const btContactSolverInfo& info) {
  const int joint_rows = m_tmpSolverNonContactConstraintPool.size();
  joint_impulse_.resize(joint_rows);
  joint_of_row_.resize(joint_rows);
  for (int r = 0; r < joint_rows; ++r) {
    joint_impulse_[r] = m_tmpSolverNonContactConstraintPool[r].m_appliedImpulse;
    joint_of_row_[r] = m_tmpSolverNonContactConstraintPool[r].m_originalContactPoint;
  }
  return btSequentialImpulseConstraintSolver::solveGroupCacheFriendlyFinish(bodies, body_count,
                                                                            info);
}

}  // namespace molecube::sim
