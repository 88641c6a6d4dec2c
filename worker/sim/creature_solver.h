// Bullet's sequential-impulse solver with its inner loop done here. Each
// iteration updates every constraint row (a joint axis, a contact normal,
// a friction direction) in turn: rows x iterations times a step, half of an
// evaluation's instructions. Debian builds Bullet without its SIMD path, so
// every row is an out-of-line call to its scalar reference code, which also
// converts to double and divides to report a residual. The loop below
// makes the same single-precision operations in the same order, inline:
// every impulse, and every trajectory, is bitwise Bullet's
// (tests/worker/creature_solver_test.cc steps creatures with both).
// Only the solver modes the simulator uses take this path; any other falls
// back to Bullet's loop.
#pragma once

#include <btBulletDynamicsCommon.h>

namespace molecube::sim {

class CreatureSolver final : public btSequentialImpulseConstraintSolver {
 protected:
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int body_count,
                                btPersistentManifold** manifolds, int manifold_count,
                                btTypedConstraint** constraints, int constraint_count,
                                const btContactSolverInfo& info, btIDebugDraw* debug) override;
};

}  // namespace molecube::sim
