// JointSystem, the exact solve of the rigid groups' hinge rows, against a
// dense solve over random trees: pools of solver bodies and rows made
// here as CreatureSolver's would be (a tree of bodies in depth-first
// order, 5 rows per joint), solved once; every row's velocity then meets
// its target, and the impulses are those of Eigen's dense LDLT of
// K = J M^-1 J^T. Fixed seeds, many trees.
#include "worker/sim/joint_system.h"

#include <memory>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "common/rng.h"
#include "worker/sim/solver_rows.h"

namespace molecube::sim {
namespace {

double Uniform(Rng& rng, double low, double high) {
  return low + (high - low) * rng.UniformReal();
}

btVector3 RandomVector(Rng& rng, double scale) {
  return btVector3(static_cast<btScalar>(Uniform(rng, -scale, scale)),
                   static_cast<btScalar>(Uniform(rng, -scale, scale)),
                   static_cast<btScalar>(Uniform(rng, -scale, scale)));
}

// A tree of `n` bodies numbered depth-first, and the rows of its n - 1
// joints in that order: the pool as CreatureSolver builds it.
struct Pool {
  std::vector<std::unique_ptr<btBoxShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> originals;
  btAlignedObjectArray<btSolverBody> bodies;
  btAlignedObjectArray<btSolverConstraint> rows;
  std::vector<int> joint_tags;  // one address per joint
  std::vector<btVector3> inverse_inertia;

  Pool(int n, Rng& rng) : joint_tags(static_cast<size_t>(n)) {
    std::vector<int> parent(static_cast<size_t>(n), -1);
    // Pre-order: each body's parent is on the path from the root to the
    // body before it.
    std::vector<int> path = {0};
    for (int i = 1; i < n; ++i) {
      path.resize(1 +
                  static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(path.size()) - 1)));
      parent[static_cast<size_t>(i)] = path.back();
      path.push_back(i);
    }
    for (int i = 0; i < n; ++i) {
      shapes.push_back(std::make_unique<btBoxShape>(btVector3(0.05f, 0.05f, 0.05f)));
      originals.push_back(std::make_unique<btRigidBody>(1.0f, nullptr, shapes.back().get()));
      btSolverBody b;  // every field set: Bullet's struct leaves them to its solver
      b.m_worldTransform.setIdentity();
      const auto inverse_mass = static_cast<btScalar>(Uniform(rng, 0.5, 4));
      b.m_invMass = btVector3(inverse_mass, inverse_mass, inverse_mass);
      b.m_linearFactor = btVector3(1, 1, 1);
      b.m_angularFactor = btVector3(1, 1, 1);
      for (btVector3* zero :
           {&b.m_deltaLinearVelocity, &b.m_deltaAngularVelocity, &b.m_pushVelocity,
            &b.m_turnVelocity, &b.m_linearVelocity, &b.m_angularVelocity, &b.m_externalForceImpulse,
            &b.m_externalTorqueImpulse})
        zero->setZero();
      b.m_originalBody = originals.back().get();
      bodies.push_back(b);
      inverse_inertia.push_back(btVector3(static_cast<btScalar>(Uniform(rng, 50, 400)),
                                          static_cast<btScalar>(Uniform(rng, 50, 400)),
                                          static_cast<btScalar>(Uniform(rng, 50, 400))));
    }
    for (int child = 1; child < n; ++child) {
      const int p = parent[static_cast<size_t>(child)];
      for (int k = 0; k < 5; ++k) {
        btSolverConstraint& row = rows.expandNonInitializing();
        row = btSolverConstraint();
        const btVector3 normal =
            (k < 3 ? RandomVector(rng, 1) : btVector3(0, 0, 0)).safeNormalize();
        const btVector3 axis = RandomVector(rng, 1).safeNormalize();
        const btVector3 arm_a = RandomVector(rng, 0.05), arm_b = RandomVector(rng, 0.05);
        // Linear rows hold the pivot (n, r x n), angular ones an axis (0, a).
        row.m_contactNormal1 = normal;
        row.m_contactNormal2 = -normal;
        row.m_relpos1CrossNormal = k < 3 ? arm_a.cross(normal) : axis;
        row.m_relpos2CrossNormal = k < 3 ? -arm_b.cross(normal) : -axis;
        row.m_angularComponentA =
            row.m_relpos1CrossNormal * inverse_inertia[static_cast<size_t>(p)];
        row.m_angularComponentB =
            row.m_relpos2CrossNormal * inverse_inertia[static_cast<size_t>(child)];
        row.m_solverBodyIdA = p;
        row.m_solverBodyIdB = child;
        row.m_lowerLimit = -SIMD_INFINITY;
        row.m_upperLimit = SIMD_INFINITY;
        row.m_cfm = 0;
        row.m_jacDiagABInv = static_cast<btScalar>(Uniform(rng, 0.1, 2));
        row.m_rhs = static_cast<btScalar>(Uniform(rng, -1, 1));
        row.m_rhsPenetration = static_cast<btScalar>(Uniform(rng, -1, 1));
        row.m_appliedImpulse = 0;
        row.m_appliedPushImpulse = 0;
        row.m_originalContactPoint = &joint_tags[static_cast<size_t>(child)];
      }
    }
  }

  // Row r's velocity from the bodies' delta velocities.
  double Velocity(int r) {
    const btSolverConstraint& row = rows[r];
    btSolverBody& a = bodies[row.m_solverBodyIdA];
    btSolverBody& b = bodies[row.m_solverBodyIdB];
    return rows::RowVelocity(
        row, a.internalGetDeltaLinearVelocity(), a.internalGetDeltaAngularVelocity(),
        b.internalGetDeltaLinearVelocity(), b.internalGetDeltaAngularVelocity());
  }
  double Target(int r) const { return double(rows[r].m_rhs) / double(rows[r].m_jacDiagABInv); }

  // K = J M^-1 J^T, dense, in double from the rows' float terms.
  Eigen::MatrixXd DenseK() const {
    const int m = rows.size();
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(m, m);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) {
        const btSolverConstraint& a = rows[i];
        const btSolverConstraint& b = rows[j];
        const auto side = [&](int body_a, const btVector3& lin_a, const btVector3& ang_a,
                              int body_b, const btVector3& lin_b, const btVector3& moved_b) {
          if (body_a != body_b)
            return 0.0;
          const double inverse_mass = bodies[body_b].m_invMass.x();
          return double(lin_a.dot(lin_b)) * inverse_mass + double(ang_a.dot(moved_b));
        };
        k(i, j) = side(a.m_solverBodyIdA, a.m_contactNormal1, a.m_relpos1CrossNormal,
                       b.m_solverBodyIdA, b.m_contactNormal1, b.m_angularComponentA) +
                  side(a.m_solverBodyIdA, a.m_contactNormal1, a.m_relpos1CrossNormal,
                       b.m_solverBodyIdB, b.m_contactNormal2, b.m_angularComponentB) +
                  side(a.m_solverBodyIdB, a.m_contactNormal2, a.m_relpos2CrossNormal,
                       b.m_solverBodyIdA, b.m_contactNormal1, b.m_angularComponentA) +
                  side(a.m_solverBodyIdB, a.m_contactNormal2, a.m_relpos2CrossNormal,
                       b.m_solverBodyIdB, b.m_contactNormal2, b.m_angularComponentB);
      }
    }
    return k;
  }
};

TEST(JointSystem, OneSolveMeetsEveryTargetWithTheDenseSolvesImpulses) {
  Rng rng(2024);
  for (int tree = 0; tree < 60; ++tree) {
    const int n = 2 + static_cast<int>(rng.UniformInt(0, 28));
    Pool pool(n, rng);
    JointSystem system;
    ASSERT_TRUE(system.Build(pool.rows, pool.bodies)) << "tree " << tree;
    const int m = pool.rows.size();
    Eigen::VectorXd target(m);
    for (int r = 0; r < m; ++r)
      target[r] = pool.Target(r);
    const Eigen::VectorXd dense = pool.DenseK().ldlt().solve(target);
    system.Solve(false);
    double scale = 0;
    for (int r = 0; r < m; ++r)
      scale = std::max(scale, std::abs(dense[r]));
    for (int r = 0; r < m; ++r) {
      ASSERT_TRUE(system.Holds(r));
      // Float rows and bodies: the velocity to float's precision of its terms.
      ASSERT_NEAR(pool.Velocity(r), target[r], 2e-3 * (1 + std::abs(target[r])))
          << "tree " << tree << " (" << n << " bodies), row " << r;
      ASSERT_NEAR(double(pool.rows[r].m_appliedImpulse), dense[r], 1e-3 * (1 + scale))
          << "tree " << tree << " (" << n << " bodies), row " << r;
    }
  }
}

// The push solve (positions) is the same system on its own targets and
// velocities, and leaves the velocity impulses alone.
TEST(JointSystem, ThePushSolveMeetsThePushTargets) {
  Rng rng(2025);
  for (int tree = 0; tree < 30; ++tree) {
    Pool pool(2 + static_cast<int>(rng.UniformInt(0, 20)), rng);
    JointSystem system;
    ASSERT_TRUE(system.Build(pool.rows, pool.bodies));
    system.Solve(true);
    for (int r = 0; r < pool.rows.size(); ++r) {
      const btSolverConstraint& row = pool.rows[r];
      btSolverBody& a = pool.bodies[row.m_solverBodyIdA];
      btSolverBody& b = pool.bodies[row.m_solverBodyIdB];
      const double push =
          rows::RowVelocity(row, a.internalGetPushVelocity(), a.internalGetTurnVelocity(),
                            b.internalGetPushVelocity(), b.internalGetTurnVelocity());
      const double wanted = double(row.m_rhsPenetration) / double(row.m_jacDiagABInv);
      ASSERT_NEAR(push, wanted, 2e-3 * (1 + std::abs(wanted))) << "tree " << tree << ", row " << r;
      ASSERT_EQ(double(row.m_appliedImpulse), 0.0);
    }
  }
}

}  // namespace
}  // namespace molecube::sim
