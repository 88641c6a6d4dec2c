// ArticulatedTree's kinematics and dynamics against their definitions, on
// random trees (random shapes, masses, inertias, axes and states from a
// fixed seed): the mass matrix is the kinetic energy's, the velocity-product
// accelerations are the twists' derivative at q̈ = 0, the linear coordinate
// is the centre of mass's velocity, and a free tree keeps its momentum.
// And TreeFactor, the mass matrix's factorisation without fill-in, against
// a dense Cholesky factor of the same matrix, and RowSolver's iterations
// against the dense solve of the same rows.
#include "worker/sim/articulated_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "worker/sim/articulated_solver.h"
#include "worker/sim/tree_factor.h"

namespace molecube::sim {
namespace {

struct RandomTree {
  ArticulatedTree tree;
  std::vector<double> mass;
  std::vector<Eigen::Vector3d> inertia;
};

Eigen::Vector3d RandomVector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

// A tree of `bodies` bodies, each joined to a random earlier one, at random
// poses, moving at a random generalized velocity.
RandomTree MakeTree(std::mt19937& rng, int bodies) {
  std::uniform_real_distribution<double> mass(0.2, 2.0), inertia(0.001, 0.02);
  RandomTree t;
  auto pose = [&] {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    p.translation() = RandomVector(rng, 0.3);
    return p;
  };
  for (int b = 0; b < bodies; ++b) {
    t.mass.push_back(mass(rng));
    t.inertia.emplace_back(inertia(rng), inertia(rng), inertia(rng));
    if (b == 0) {
      t.tree.AddRoot(t.mass[0], t.inertia[0], pose());
    } else {
      const int parent = std::uniform_int_distribution<int>(0, b - 1)(rng);
      const Eigen::Isometry3d at = pose();
      const Eigen::Vector3d anchor =
          0.5 * (at.translation() + t.tree.Pose(parent).translation()) + RandomVector(rng, 0.05);
      t.tree.AddChild(parent, t.mass[b], t.inertia[b], at, anchor,
                      RandomVector(rng, 1.0).normalized(), b % 2 == 0 ? 1.0 : -1.0);
    }
  }
  for (int k = 0; k < t.tree.DofCount(); ++k)
    t.tree.Velocity()(k) = std::uniform_real_distribution<double>(-3, 3)(rng);
  t.tree.Update();
  return t;
}

double KineticEnergy(const RandomTree& t) {
  double e = 0;
  for (int b = 0; b < t.tree.BodyCount(); ++b) {
    const Eigen::Matrix3d r = t.tree.Pose(b).linear();
    const Eigen::Matrix3d inertia =
        r * t.inertia[static_cast<size_t>(b)].asDiagonal() * r.transpose();
    const Eigen::Vector3d w = t.tree.AngularVelocity(b);
    e += 0.5 * t.mass[static_cast<size_t>(b)] * t.tree.LinearVelocity(b).squaredNorm() +
         0.5 * w.dot(inertia * w);
  }
  return e;
}

Eigen::Vector3d Momentum(const RandomTree& t) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int b = 0; b < t.tree.BodyCount(); ++b)
    p += t.mass[static_cast<size_t>(b)] * t.tree.LinearVelocity(b);
  return p;
}

Eigen::Vector3d AngularMomentum(const RandomTree& t) {
  Eigen::Vector3d l = Eigen::Vector3d::Zero();
  for (int b = 0; b < t.tree.BodyCount(); ++b) {
    const Eigen::Matrix3d r = t.tree.Pose(b).linear();
    const Eigen::Matrix3d inertia =
        r * t.inertia[static_cast<size_t>(b)].asDiagonal() * r.transpose();
    l += inertia * t.tree.AngularVelocity(b) +
         t.mass[static_cast<size_t>(b)] *
             t.tree.Pose(b).translation().cross(t.tree.LinearVelocity(b));
  }
  return l;
}

TEST(ArticulatedTree, MassMatrixGivesTheKineticEnergy) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const RandomTree t = MakeTree(rng, 2 + trial % 9);
    Eigen::MatrixXd mass;
    t.tree.MassMatrix(&mass);
    Eigen::VectorXd v;
    t.tree.SolveVelocity(&v);
    const double expected = KineticEnergy(t);
    EXPECT_NEAR(0.5 * v.dot(mass * v), expected, 1e-10 * expected) << "trial " << trial;
    EXPECT_TRUE(mass.isApprox(mass.transpose(), 1e-12)) << "trial " << trial;
  }
}

TEST(ArticulatedTree, SolveAndStateVelocitiesAreTheSameMotion) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 50; ++trial) {
    RandomTree t = MakeTree(rng, 2 + trial % 9);
    Eigen::VectorXd solve, back;
    t.tree.SolveVelocity(&solve);
    t.tree.StateVelocity(solve, &back);
    EXPECT_TRUE(back.isApprox(t.tree.Velocity(), 1e-12)) << "trial " << trial;
    // The root body's velocity is the solve's linear coordinate.
    EXPECT_TRUE(t.tree.LinearVelocity(0).isApprox(solve.head<3>(), 1e-12)) << "trial " << trial;
  }
}

TEST(ArticulatedTree, LinearCoordinateIsTheCentreOfMassVelocity) {
  std::mt19937 rng(6);
  for (int trial = 0; trial < 50; ++trial) {
    const RandomTree t = MakeTree(rng, 2 + trial % 9);
    double total = 0;
    for (double m : t.mass)
      total += m;
    EXPECT_TRUE(Momentum(t).isApprox(total * t.tree.Velocity().head<3>(), 1e-12))
        << "trial " << trial;
  }
}

// A free tree in zero gravity, integrated with a small step: its linear
// momentum is kept exactly (it is a coordinate), and its energy and its
// angular momentum (about the origin) are kept to the step's first-order
// error. Both catch a wrong velocity-product or gyroscopic term, which
// makes them drift at any step.
TEST(ArticulatedTree, FreeTreeKeepsItsMomentumAndEnergyStaysBounded) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    RandomTree t = MakeTree(rng, 3 + trial % 6);
    const Eigen::Vector3d p0 = Momentum(t);
    const double e0 = KineticEnergy(t);
    const Eigen::Vector3d l0 = AngularMomentum(t);
    double scale_l = 0;  // what the bodies carry one by one
    for (int b = 0; b < t.tree.BodyCount(); ++b)
      scale_l += t.mass[static_cast<size_t>(b)] *
                 t.tree.Pose(b).translation().cross(t.tree.LinearVelocity(b)).norm();
    Eigen::MatrixXd mass;
    Eigen::VectorXd forces;
    double worst_energy = 0;
    const double dt = 1e-4;
    for (int step = 0; step < 2000; ++step) {
      t.tree.MassMatrix(&mass);
      t.tree.BiasForces(Eigen::Vector3d::Zero(), &forces);
      Eigen::VectorXd v;
      t.tree.SolveVelocity(&v);
      v += dt * mass.llt().solve(forces);
      t.tree.StateVelocity(v, &t.tree.Velocity());
      const Eigen::VectorXd state = t.tree.Velocity();
      t.tree.Integrate(dt, state);
      worst_energy = std::max(worst_energy, std::abs(KineticEnergy(t) - e0));
    }
    EXPECT_LT((Momentum(t) - p0).norm(), 1e-9 * (1 + p0.norm())) << "trial " << trial;
    // Energy is a consequence of the bias forces being right: a wrong
    // Coriolis term makes it drift at first order in the step.
    EXPECT_LT(worst_energy, 1e-3 * e0) << "trial " << trial;
    EXPECT_LT((AngularMomentum(t) - l0).norm(), 1e-3 * (scale_l + l0.norm())) << "trial " << trial;
  }
}

// A random tree and, every other trial, a second one (a free box): two
// roots in one generalized velocity, as a task's world has.
RandomTree MakeForest(std::mt19937& rng, int trial) {
  RandomTree t = MakeTree(rng, 2 + trial % 12);
  if (trial % 2 == 1) {
    Eigen::Isometry3d box = Eigen::Isometry3d::Identity();
    box.translation() = RandomVector(rng, 1.0);
    t.tree.AddRoot(0.5, {0.004, 0.005, 0.006}, box);
  }
  return t;
}

// The coordinates of body b's rows as the solver takes them: descending.
std::vector<int> Support(const ArticulatedTree& tree, int body) {
  return {tree.Dofs(body).rbegin(), tree.Dofs(body).rend()};
}

TEST(TreeFactor, SolvesLikeADenseCholeskyFactor) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    const RandomTree t = MakeForest(rng, trial);
    Eigen::MatrixXd mass;
    t.tree.MassMatrix(&mass);
    TreeFactor factor;
    ASSERT_TRUE(factor.Compute(mass, t.tree.DofParents()));
    const Eigen::VectorXd b = Eigen::VectorXd::Random(t.tree.DofCount());
    Eigen::VectorXd x = b;
    factor.Solve(&x);
    const Eigen::VectorXd expected = mass.llt().solve(b);
    EXPECT_TRUE(x.isApprox(expected, 1e-9)) << "trial " << trial;
  }
}

// What the solver relies on: for rows J and K on two bodies' coordinates,
// y = L⁻ᵀ Jᵀ computed on J's coordinates alone gives yᵀ D⁻¹ z = J M⁻¹ Kᵀ,
// and L⁻¹ D⁻¹ y = M⁻¹ Jᵀ. With any fill-in, y would be nonzero elsewhere,
// the restricted half solve would miss those terms, and both would fail.
TEST(TreeFactor, HalfSolvesOnABodysPathGiveTheEffectiveMasses) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 60; ++trial) {
    const RandomTree t = MakeForest(rng, trial);
    const int n = t.tree.DofCount();
    Eigen::MatrixXd mass;
    t.tree.MassMatrix(&mass);
    TreeFactor factor;
    ASSERT_TRUE(factor.Compute(mass, t.tree.DofParents()));
    const Eigen::LLT<Eigen::MatrixXd> dense(mass);
    std::uniform_int_distribution<int> pick(0, t.tree.BodyCount() - 1);
    const int a = pick(rng), b = pick(rng);
    Eigen::VectorXd j = Eigen::VectorXd::Zero(n), k = Eigen::VectorXd::Zero(n);
    for (int c : t.tree.Dofs(a))
      j(c) = std::uniform_real_distribution<double>(-1, 1)(rng);
    for (int c : t.tree.Dofs(b))
      k(c) = std::uniform_real_distribution<double>(-1, 1)(rng);
    Eigen::VectorXd y = j, z = k;
    factor.TransposeSolve(Support(t.tree, a), &y);
    factor.TransposeSolve(Support(t.tree, b), &z);
    Eigen::VectorXd scaled(n);
    for (int c = 0; c < n; ++c)
      scaled(c) = y(c) / factor.Diagonal(c);
    const double jj = j.dot(dense.solve(j)), jk = j.dot(dense.solve(k));
    EXPECT_NEAR(y.dot(scaled), jj, 1e-9 * std::abs(jj)) << "trial " << trial;
    EXPECT_NEAR(scaled.dot(z), jk, 1e-9 * (std::abs(jk) + jj)) << "trial " << trial;
    factor.LowerSolve(&scaled);
    EXPECT_TRUE(scaled.isApprox(dense.solve(j), 1e-9)) << "trial " << trial;
    // And a row's J v is yᵀ (L v), for any v: how the substeps read the
    // step's rows at a new velocity.
    const Eigen::VectorXd v = Eigen::VectorXd::Random(n);
    Eigen::VectorXd lv = v;
    factor.LowerMultiply(&lv);
    EXPECT_NEAR(y.dot(lv), j.dot(v), 1e-9 * (std::abs(j.dot(v)) + j.norm() * v.norm()))
        << "trial " << trial;
  }
}

// A diverged state's matrix (a negative or NaN pivot) is refused, for the
// world to report the state, and a programming error (sizes) throws.
TEST(TreeFactor, RefusesAMatrixThatIsNotPositiveDefinite) {
  Eigen::MatrixXd mass = Eigen::MatrixXd::Identity(3, 3);
  TreeFactor factor;
  EXPECT_TRUE(factor.Compute(mass, {-1, 0, 1}));
  mass(1, 1) = -1;
  EXPECT_FALSE(factor.Compute(mass, {-1, 0, 1}));
  mass(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(factor.Compute(mass, {-1, 0, 1}));
  EXPECT_THROW((void)factor.Compute(mass, {-1, 0}), std::invalid_argument);
}

// A motor row of the solver on body b's coordinates with a random J: its
// y = L⁻ᵀ Jᵀ on the support, as the world fills it. Returns J (dense).
Eigen::VectorXd FillRow(const ArticulatedTree& tree, const TreeFactor& factor, int body,
                        std::mt19937& rng, SolverRow* row) {
  const int n = tree.DofCount();
  Eigen::VectorXd j = Eigen::VectorXd::Zero(n);
  for (int c : tree.Dofs(body))
    j(c) = std::uniform_real_distribution<double>(-1, 1)(rng);
  row->support = Support(tree, body);
  Eigen::VectorXd y = j;
  factor.TransposeSolve(row->support, &y);
  row->y.clear();
  for (int c : row->support)
    row->y.push_back(y(c));
  return j;
}

// RowSolver's Gauss-Seidel against the dense solve of the same rows: with
// limits it never meets, each row's J v reaches its target, and the end
// velocity is v_free + M⁻¹ Jᵀ λ with (J M⁻¹ Jᵀ) λ = target - J v_free.
TEST(RowSolver, UnclampedRowsReachTheirTargetsAsTheDenseSolveDoes) {
  std::mt19937 rng(13);
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const RandomTree t = MakeForest(rng, trial);
    const int n = t.tree.DofCount();
    Eigen::MatrixXd mass;
    t.tree.MassMatrix(&mass);
    TreeFactor factor;
    ASSERT_TRUE(factor.Compute(mass, t.tree.DofParents()));
    const int rows = 1 + trial % std::min(4, t.tree.BodyCount());
    const Eigen::VectorXd free = Eigen::VectorXd::Random(n);
    RowSolver solver;
    solver.Begin(n);
    Eigen::MatrixXd jacobian(rows, n);
    Eigen::VectorXd target(rows);
    std::uniform_int_distribution<int> pick(0, t.tree.BodyCount() - 1);
    for (int r = 0; r < rows; ++r) {
      SolverRow& row = solver.AddMotor();
      jacobian.row(r) = FillRow(t.tree, factor, pick(rng), rng, &row).transpose();
      target(r) = std::uniform_real_distribution<double>(-2, 2)(rng);
      row.free_velocity = jacobian.row(r).dot(free);
      row.target = target(r);
      row.lower = -1e9;
      row.upper = 1e9;
    }
    solver.Prepare(factor);
    Eigen::VectorXd v = free;
    solver.Solve(2000, &v);
    const Eigen::LLT<Eigen::MatrixXd> dense(mass);
    const Eigen::MatrixXd minv_jt = dense.solve(jacobian.transpose());
    const Eigen::MatrixXd k = jacobian * minv_jt;
    // Rows on one body may be (nearly) dependent: compare where K is well posed.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(k);
    if (svd.singularValues().minCoeff() < 1e-3 * svd.singularValues().maxCoeff())
      continue;
    ++compared;
    const Eigen::VectorXd lambda = k.ldlt().solve(target - jacobian * free);
    const Eigen::VectorXd expected = free + minv_jt * lambda;
    for (int r = 0; r < rows; ++r) {
      EXPECT_NEAR(jacobian.row(r).dot(v), target(r), 1e-6 * (1 + std::abs(target(r))))
          << "trial " << trial << " row " << r;
      EXPECT_NEAR(solver.Motor(r).impulse, lambda(r), 1e-5 * (1 + std::abs(lambda(r))))
          << "trial " << trial << " row " << r;
    }
    EXPECT_TRUE(v.isApprox(expected, 1e-6)) << "trial " << trial;
  }
  EXPECT_GE(compared, 30) << "too few well-posed row sets";
}

// A single row clamped by its limits stops at the limit: its impulse is
// the unclamped one clamped, and the velocity moves by that much.
TEST(RowSolver, AClampedRowStopsAtItsLimit) {
  std::mt19937 rng(14);
  for (int trial = 0; trial < 40; ++trial) {
    const RandomTree t = MakeForest(rng, trial);
    const int n = t.tree.DofCount();
    Eigen::MatrixXd mass;
    t.tree.MassMatrix(&mass);
    TreeFactor factor;
    ASSERT_TRUE(factor.Compute(mass, t.tree.DofParents()));
    const Eigen::VectorXd free = Eigen::VectorXd::Random(n);
    RowSolver solver;
    solver.Begin(n);
    SolverRow& row = solver.AddMotor();
    std::uniform_int_distribution<int> pick(0, t.tree.BodyCount() - 1);
    const Eigen::VectorXd j = FillRow(t.tree, factor, pick(rng), rng, &row);
    const Eigen::LLT<Eigen::MatrixXd> dense(mass);
    const double k = j.dot(dense.solve(j));
    row.free_velocity = j.dot(free);
    row.target = row.free_velocity + (trial % 2 == 0 ? 1.0 : -1.0) * k;  // needs an impulse of ±1
    row.lower = -0.25;
    row.upper = 0.5;
    solver.Prepare(factor);
    Eigen::VectorXd v = free;
    solver.Solve(10, &v);
    const double lambda = trial % 2 == 0 ? 0.5 : -0.25;
    EXPECT_NEAR(solver.Motor(0).impulse, lambda, 1e-12) << "trial " << trial;
    EXPECT_TRUE(v.isApprox(free + dense.solve(j) * lambda, 1e-9)) << "trial " << trial;
  }
}

}  // namespace
}  // namespace molecube::sim
