#include "worker/sim/creature_solver.h"

#include <emmintrin.h>

namespace molecube::sim {

namespace {

// SSE2 (part of every x86-64 CPU), one lane per component: the same
// single-precision operations in the same order as btVector3's. btVector3
// has an unused w lane, ignored here; Debian builds it unaligned.
inline __m128 Load(const btVector3& v) { return _mm_loadu_ps(v.m_floats); }

// x*x' + y*y' + z*z', summed in the order btVector3::dot sums them.
inline float Dot(__m128 a, __m128 b) {
  const __m128 m = _mm_mul_ps(a, b);
  const __m128 y = _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 1, 1, 1));
  const __m128 z = _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 2, 2, 2));
  return _mm_cvtss_f32(_mm_add_ss(_mm_add_ss(m, y), z));
}

// The impulse that meets the row's target velocity, before the limits.
// (Bullet declares the velocity getters non-const.)
inline btScalar UnclampedImpulse(btSolverBody& a, btSolverBody& b, const btSolverConstraint& row) {
  btScalar delta = row.m_rhs - btScalar(row.m_appliedImpulse) * row.m_cfm;
  const btScalar velocity_a = Dot(Load(row.m_contactNormal1), Load(a.internalGetDeltaLinearVelocity())) +
                              Dot(Load(row.m_relpos1CrossNormal), Load(a.internalGetDeltaAngularVelocity()));
  const btScalar velocity_b = Dot(Load(row.m_contactNormal2), Load(b.internalGetDeltaLinearVelocity())) +
                              Dot(Load(row.m_relpos2CrossNormal), Load(b.internalGetDeltaAngularVelocity()));
  delta -= velocity_a * row.m_jacDiagABInv;
  delta -= velocity_b * row.m_jacDiagABInv;
  return delta;
}

// As btSolverBody::internalApplyImpulse: linear += (normal * inverse mass)
// * impulse * linear factor; angular += component * (impulse * angular factor).
inline void ApplyTo(btSolverBody& body, const btVector3& normal, const btVector3& angular, btScalar impulse) {
  if (!body.m_originalBody) return;  // the fixed ground
  const __m128 magnitude = _mm_set1_ps(impulse);
  const __m128 linear = _mm_mul_ps(
      _mm_mul_ps(_mm_mul_ps(Load(normal), Load(body.internalGetInvMass())), magnitude),
      Load(body.m_linearFactor));
  btVector3& linear_velocity = body.internalGetDeltaLinearVelocity();
  _mm_storeu_ps(linear_velocity.m_floats, _mm_add_ps(Load(linear_velocity), linear));
  const __m128 turn = _mm_mul_ps(Load(angular), _mm_mul_ps(magnitude, Load(body.m_angularFactor)));
  btVector3& angular_velocity = body.internalGetDeltaAngularVelocity();
  _mm_storeu_ps(angular_velocity.m_floats, _mm_add_ps(Load(angular_velocity), turn));
}

inline void Apply(btSolverBody& a, btSolverBody& b, const btSolverConstraint& row, btScalar delta) {
  ApplyTo(a, row.m_contactNormal1, row.m_angularComponentA, delta);
  ApplyTo(b, row.m_contactNormal2, row.m_angularComponentB, delta);
}

// One row: its impulse, clamped to the row's limits, applied to both
// bodies. Joints, motors and friction have both limits; contact normals
// only the lower one (they push, never pull). Returns the change of
// impulse: the solver stops early only once every row's is exactly 0 (its
// threshold is 0), which this decides as well as Bullet's scaled residual.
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

constexpr auto ResolveRow = Resolve<true>;
constexpr auto ResolveRowLowerLimit = Resolve<false>;

}  // namespace

btScalar CreatureSolver::solveSingleIteration(int iteration, btCollisionObject** bodies,
                                              int body_count, btPersistentManifold** manifolds,
                                              int manifold_count, btTypedConstraint** constraints,
                                              int constraint_count, const btContactSolverInfo& info,
                                              btIDebugDraw* debug) {
  // Only the plain order: no shuffling, friction after all contacts, one
  // friction direction, no rolling friction (none of it is used here).
  const int other_modes = SOLVER_RANDMIZE_ORDER | SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS |
                          SOLVER_USE_2_FRICTION_DIRECTIONS;
  if ((info.m_solverMode & other_modes) != 0 || m_tmpSolverContactRollingFrictionConstraintPool.size() > 0) {
    return btSequentialImpulseConstraintSolver::solveSingleIteration(
        iteration, bodies, body_count, manifolds, manifold_count, constraints, constraint_count, info,
        debug);
  }
  btScalar residual = 0;
  auto solved = [&](btScalar delta) { residual = btMax(residual, delta * delta); };

  // Joint rows (a joint may ask for more iterations than the rest).
  for (int j = 0; j < m_tmpSolverNonContactConstraintPool.size(); ++j) {
    btSolverConstraint& row = m_tmpSolverNonContactConstraintPool[m_orderNonContactConstraintPool[j]];
    if (iteration < row.m_overrideNumSolverIterations) {
      solved(ResolveRow(m_tmpSolverBodyPool[row.m_solverBodyIdA], m_tmpSolverBodyPool[row.m_solverBodyIdB], row));
    }
  }
  if (iteration >= info.m_numIterations) return residual;
  // (Bullet would also call each constraint's solveConstraintObsolete here:
  // hinges built as rigid_group_world.cc builds them do nothing in it.)
  for (int j = 0; j < m_tmpSolverContactConstraintPool.size(); ++j) {
    const btSolverConstraint& row = m_tmpSolverContactConstraintPool[m_orderTmpConstraintPool[j]];
    solved(ResolveRowLowerLimit(m_tmpSolverBodyPool[row.m_solverBodyIdA],
                                m_tmpSolverBodyPool[row.m_solverBodyIdB], row));
  }
  // Friction, bounded by the friction coefficient times its contact's
  // normal impulse.
  for (int j = 0; j < m_tmpSolverContactFrictionConstraintPool.size(); ++j) {
    btSolverConstraint& row = m_tmpSolverContactFrictionConstraintPool[m_orderFrictionConstraintPool[j]];
    const btScalar normal = m_tmpSolverContactConstraintPool[row.m_frictionIndex].m_appliedImpulse;
    if (normal > btScalar(0)) {
      row.m_lowerLimit = -(row.m_friction * normal);
      row.m_upperLimit = row.m_friction * normal;
      solved(ResolveRow(m_tmpSolverBodyPool[row.m_solverBodyIdA], m_tmpSolverBodyPool[row.m_solverBodyIdB], row));
    }
  }
  return residual;
}

}  // namespace molecube::sim
