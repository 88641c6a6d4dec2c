
// The physics validation suite: each test measures one figure of a world
// against its analytic value, prints both, and holds it to the tolerance
// written beside it. Every test runs once per world (the rigid groups, the
// articulated tree, and the articulated tree in 2 substeps of 10
// iterations, which holds its contacts and rows over the step:
// Worlds/Physics.X/RIGID_GROUPS, /ARTICULATED and /DEFAULT),
// to the same tolerances. docs/simulation.md quotes the figures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "common/genome_file.h"
#include "common/random_creature.h"
#include "common/representations/articulated_spec.h"
#include "common/representations/mujoco_spec.h"
#include "common/representations/rigid_groups_spec.h"
#include "worker/sim/creature_layout.h"
#include "worker/sim/creature_world.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/simulator.h"

namespace molecube::sim {
namespace {

constexpr double kPi = std::numbers::pi;

Genome Example(const std::string& name) {
  return LoadGenomeFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/" + name + ".pbtxt", 30);
}

Genome WithoutAmplitude(Genome g) {
  for (Module& m : g.modules)
    for (int i = 0; i < m.gene.size(); i += kSineTermValues)
      m.gene.set(i, 0);  // each term's amplitude
  return g;
}

void Report(const char* what, double measured, const char* unit, double expected,
            const char* tolerance) {
  std::printf("[figure] %-58s %12.6g %-6s (expected %.6g, tolerance %s)\n", what, measured, unit,
              expected, tolerance);
}

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto low = static_cast<size_t>(std::floor(at));
  const size_t high = std::min(low + 1, v.size() - 1);
  return v[low] + (at - static_cast<double>(low)) * (v[high] - v[low]);
}

// A world the suite runs on: a representation, its solver's steps and its
// motor. DEFAULT is SimConfig's own; the others are the worlds the default
// was chosen from, with the velocity-row motor of 4.85 N*m they were
// measured with.
struct World {
  const char* name;
  RepresentationChoice representation;
  int substeps;
  int iterations;
  bool velocity_row_motor;
  SimConfig Config() const {
    SimConfig c;
    c.representation = representation;
    c.solver.substeps = substeps;
    c.solver_iterations = iterations;
    if (velocity_row_motor) {
      c.motor = MotorSpec{.model = MotorModel::kVelocityRow, .position_gain_per_s = 0};
      c.motor_max_torque_nm = 4.85;
    }
    return c;
  }
  friend void PrintTo(const World& world, std::ostream* out) { *out << world.name; }
};

// The suite, per world.
class Physics : public ::testing::TestWithParam<World> {
 protected:
  static SimConfig Config() { return GetParam().Config(); }
};

// A creature in a fresh world of c.representation, with the mass properties
// the energy and momentum checks need.
struct Scene {
  Scene(const Genome& genome, const SimConfig& c, double lift)
      : config(c),
        layout(BuildLayout(genome, c, lift)),
        bodies(BuildCreatureBodies(layout, c)),
        world(BuildWorld(layout, c)) {}

  void HoldStill() {
    for (size_t j = 0; j < layout.joints.size(); ++j)
      world->SetMotorTarget(static_cast<int>(j), 0);
  }
  double Mass() const {
    double m = 0;
    for (const GroupBody& g : bodies.groups)
      m += g.mass;
    return m;
  }
  Eigen::Vector3d Com() const { return CentreOfMass(layout, *world); }
  // Group g's inertia tensor about its centre of mass, world axes, now.
  Eigen::Matrix3d Inertia(int g) const {
    const Eigen::Matrix3d r = world->Group(g).pose.linear() * bodies.groups[g].frame.linear();
    return r * bodies.groups[g].principal_inertia.asDiagonal() * r.transpose();
  }
  double KineticEnergy() const {
    double e = 0;
    for (int g = 0; g < layout.group_count; ++g) {
      const GroupState s = world->Group(g);
      e += 0.5 * bodies.groups[g].mass * s.linear_velocity.squaredNorm() +
           0.5 * s.angular_velocity.dot(Inertia(g) * s.angular_velocity);
    }
    return e;
  }
  Eigen::Vector3d Momentum() const {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int g = 0; g < layout.group_count; ++g)
      p += bodies.groups[g].mass * world->Group(g).linear_velocity;
    return p;
  }
  Eigen::Vector3d AngularMomentum() const {  // about the origin
    Eigen::Vector3d l = Eigen::Vector3d::Zero();
    for (int g = 0; g < layout.group_count; ++g) {
      const GroupState s = world->Group(g);
      l += Inertia(g) * s.angular_velocity + bodies.groups[g].mass * s.com.cross(s.linear_velocity);
    }
    return l;
  }
  // The largest distance between where a joint's two groups put its pivot.
  double PivotDrift() const {
    double worst = 0;
    for (const Joint& j : layout.joints) {
      const Eigen::Vector3d plus = world->Group(j.plus_group).pose * j.anchor;
      const Eigen::Vector3d minus = world->Group(j.minus_group).pose * j.anchor;
      worst = std::max(worst, (plus - minus).norm());
    }
    return worst;
  }

  SimConfig config;
  CreatureLayout layout;
  CreatureBodies bodies;
  std::unique_ptr<CreatureWorld> world;
};

// --- Friction -------------------------------------------------------------

// The 2x2x2 block on a ground tilted by `tilt_deg` towards `azimuth_deg`:
// its displacement (m) along the slope's fall line and across it after
// `seconds`, and its acceleration along the fall line over the last second.
struct Slide {
  double along = 0, across = 0, acceleration = 0;
};
Slide SlideOnIncline(const SimConfig& base, double tilt_deg, double azimuth_deg, double seconds) {
  SimConfig config = base;
  config.ground_tilt_deg = tilt_deg;
  config.ground_tilt_azimuth_deg = azimuth_deg;
  Scene scene(Example("passive_block"), config, 0.0005);
  const Eigen::Vector3d down(std::cos(azimuth_deg * kPi / 180), std::sin(azimuth_deg * kPi / 180),
                             0);
  const Eigen::Vector3d side(-down.y(), down.x(), 0);
  const Eigen::Vector3d start = scene.Com();
  const int steps = static_cast<int>(std::lround(seconds / config.time_step_s));
  const int second = static_cast<int>(std::lround(1 / config.time_step_s));
  std::vector<double> along;
  for (int i = 0; i < steps; ++i) {
    scene.world->Step();
    along.push_back((scene.Com() - start).dot(down));
  }
  Slide s;
  s.along = along.back();
  s.across = (scene.Com() - start).dot(side);
  const double h = config.time_step_s * (second / 2);
  const double a = along[steps - 1], b = along[steps - 1 - second / 2],
               c = along[steps - 1 - 2 * (second / 2)];
  s.acceleration = (a - 2 * b + c) / (h * h);
  return s;
}

// Azimuths that are not coordinate axes: one friction direction, or two
// clamped as a box, would hold or slide differently along them.
const double kAzimuths[] = {0.0, 30.0, 45.0, 110.0, 200.0};

TEST_P(Physics, BlockOnInclineHoldsBelowTheFrictionAngle) {
  const double mu = SimConfig{}.friction;
  const double angle = std::atan(mu) * 180 / kPi;
  for (double azimuth : kAzimuths) {
    const Slide s = SlideOnIncline(Config(), 0.9 * angle, azimuth, 10);
    char what[96];
    std::snprintf(what, sizeof what, "block at 0.9 atan(mu) = %.1f deg, azimuth %.0f: slid",
                  0.9 * angle, azimuth);
    Report(what, std::hypot(s.along, s.across) * 1000, "mm", 0, "< 1 mm in 10 s");
    EXPECT_LT(std::hypot(s.along, s.across), 0.001) << "azimuth " << azimuth;
  }
}

TEST_P(Physics, BlockOnInclineSlidesAboveTheFrictionAngleDownTheFallLine) {
  const double mu = SimConfig{}.friction;
  const double g = SimConfig{}.gravity_m_s2;
  const double tilt = std::atan(1.15 * mu);  // 42.6 degrees: below the block's tipping angle
  const double expected = g * (std::sin(tilt) - mu * std::cos(tilt));
  for (double azimuth : kAzimuths) {
    const Slide s = SlideOnIncline(Config(), tilt * 180 / kPi, azimuth, 3);
    char what[96];
    std::snprintf(what, sizeof what, "block at %.1f deg, azimuth %.0f: acceleration",
                  tilt * 180 / kPi, azimuth);
    Report(what, s.acceleration, "m/s^2", expected, "0.5%");
    EXPECT_NEAR(s.acceleration, expected, 0.005 * expected) << "azimuth " << azimuth;
    std::snprintf(what, sizeof what, "block at %.1f deg, azimuth %.0f: across / along",
                  tilt * 180 / kPi, azimuth);
    Report(what, s.across / s.along, "", 0, "< 0.1%");
    EXPECT_LT(std::abs(s.across), 0.001 * s.along) << "azimuth " << azimuth;
  }
}

// --- Free fall, a drop that comes to rest --------------------------------

TEST_P(Physics, FreeFallTakesSqrtTwoHOverG) {
  SimConfig config = Config();
  const double height = 1.0;  // m above the ground
  Scene scene(Example("passive_block"), config, height);
  const double z0 = scene.Com().z();
  int steps = 0;
  while (z0 - scene.Com().z() < 0.9 * height) {
    scene.world->Step();
    ++steps;
  }
  const double measured = steps * config.time_step_s;
  const double expected = std::sqrt(2 * 0.9 * height / config.gravity_m_s2);
  Report("time to fall 0.9 m", measured, "s", expected, "one step");
  EXPECT_NEAR(measured, expected, config.time_step_s);
}

// A block dropped with restitution e leaves the ground at e times the
// speed it hit it with, so it rises to e^2 of the height it fell.
TEST_P(Physics, BlockBouncesToRestitutionSquaredOfItsDrop) {
  if (Config().representation.kind() == MujocoSpec::kKind)
    GTEST_SKIP()
        << "MuJoCo's contacts have a damping ratio, not a restitution (MUJOCO refuses one)";
  SimConfig config = Config();
  config.restitution = 0.5;
  const double height = 0.5;  // m, from the block's lowest face
  Scene scene(Example("passive_block"), config, height);
  const double rest_z = scene.Com().z() - height;
  bool hit = false;
  double peak = 0;
  for (int step = 0; step < 120; ++step) {
    scene.world->Step();
    const double z = scene.Com().z() - rest_z;
    hit = hit || z < 0.01;
    if (hit)
      peak = std::max(peak, z);
  }
  const double expected = config.restitution * config.restitution * height;
  Report("block dropped 0.5 m at restitution 0.5: rebound", peak, "m", expected, "15%");
  EXPECT_NEAR(peak, expected, 0.15 * expected);
}

TEST_P(Physics, DroppedTreeComesToRestAndNeverGainsEnergy) {
  RandomCreatureOptions options;
  options.passive_fraction = 0.3;
  Rng rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    SimConfig config = Config();
    const Genome tree = RandomCreature(8 + 2 * trial, options, rng);
    Scene scene(tree, config, 2 * config.module_size_m);
    const double mg = scene.Mass() * config.gravity_m_s2;
    const double released = mg * scene.Com().z();  // energy at release, above z = 0
    double worst_excess = -1e9;
    for (int step = 0; step < 1200; ++step) {
      scene.HoldStill();
      scene.world->Step();
      const double energy = scene.KineticEnergy() + mg * scene.Com().z();
      worst_excess = std::max(worst_excess, energy - released);
    }
    const double drop = mg * (2 * config.module_size_m);  // the energy the fall can release
    char what[96];
    std::snprintf(what, sizeof what, "dropped tree %d: largest energy gain / fall energy", trial);
    Report(what, worst_excess / drop, "", 0, "< 1%");
    EXPECT_LT(worst_excess, 0.01 * drop) << "trial " << trial;
    std::snprintf(what, sizeof what, "dropped tree %d: kinetic energy after 20 s / fall energy",
                  trial);
    Report(what, scene.KineticEnergy() / drop, "", 0, "< 1e-5");
    EXPECT_LT(scene.KineticEnergy(), 1e-5 * drop) << "trial " << trial;
  }
}

// --- The motor ---------------------------------------------------------------

// A heavy passive base, a molecube on top, and a second molecube on the
// first one's "+" half as the load (its own motor holds it rigid). At
// assembly the load's weight m g, one module from the first joint's
// centre along +x, turns it about its diagonal (1,1,1)/sqrt(3) with a
// torque of m g size / sqrt(3).
Genome MotorRig() {
  const Gene hold = SineGene({{0, 0, 0}, {0, 0, 0}});
  constexpr uint8_t kBack = 1 << 1, kUp = 1 << 2, kLeft = 1 << 4, kRight = 1 << 5;
  return Genome{
      {Module{ModuleType::kPassive, 0, kBack | kUp | kLeft, {}},
       Module{ModuleType::kPassive, 0, 0, {}}, Module{ModuleType::kMolecube, 0, kRight, hold},
       Module{ModuleType::kMolecube, 0, 0, hold}, Module{ModuleType::kPassive, 0, 0, {}}}};
}

// Both motors commanded to hold (velocity 0) with the given torque limit:
// the first joint's angle after `seconds`, and its angular acceleration
// over 3 steps once the rig has landed (it starts 0.5 mm up, and the
// landing's impulse swings the load in whichever step it falls).
struct Hold {
  double angle = 0, acceleration = 0, inertia = 0;
  double gravity_torque = 0;  // about the axis on what it carries, over those 3 steps
  double speed = 0;           // the joint's mean |velocity| at those steps
};
Hold HoldLoad(const SimConfig& base, double torque_limit, double seconds, double command = 0) {
  SimConfig config = base;
  config.motor_max_torque_nm = torque_limit;
  config.passive_mass_kg = 10;    // the base stays put
  config.self_collision = false;  // the load sweeps a cone that passes through the base
  Scene scene(MotorRig(), config, 0.0005);
  const Joint& joint = scene.layout.joints[0];
  Hold h;
  // The load's inertia about the joint axis: every group the first joint
  // carries (its plus group and the groups past it).
  const Eigen::Vector3d axis = joint.axis;
  std::vector<int> carried;
  for (int g = 0; g < scene.layout.group_count; ++g) {
    bool is_carried = false;
    for (int up = g; up >= 0; up = scene.layout.group_parent[up])
      is_carried |= up == joint.plus_group;
    if (!is_carried)
      continue;
    carried.push_back(g);
    const Eigen::Vector3d r = scene.world->Group(g).com - joint.anchor;
    h.inertia += axis.dot(scene.Inertia(g) * axis) +
                 scene.bodies.groups[g].mass * r.cross(axis).squaredNorm();
  }
  // Gravity's torque about the axis on the carried groups, where they are
  // now (the base stays put, so the axis does too).
  const auto gravity_torque = [&] {
    double torque = 0;
    for (int g : carried) {
      const Eigen::Vector3d r = scene.world->Group(g).com - joint.anchor;
      const Eigen::Vector3d weight(0, 0, -scene.bodies.groups[g].mass * config.gravity_m_s2);
      torque += r.cross(weight).dot(axis);
    }
    return std::abs(torque);
  };
  const int steps = static_cast<int>(std::lround(seconds / config.time_step_s));
  for (int step = 0; step < steps; ++step) {
    scene.HoldStill();
    scene.world->SetMotorTarget(0, command);
    scene.world->Step();
    if (step == 2 || step == 5) {
      const Eigen::Vector3d w = scene.world->Group(joint.plus_group).angular_velocity -
                                scene.world->Group(joint.minus_group).angular_velocity;
      h.acceleration += (step == 2 ? -1 : 1) * w.dot(axis) / (3 * config.time_step_s);
      h.gravity_torque += gravity_torque() / 2;
      h.speed += std::abs(w.dot(axis)) / 2;
    }
  }
  h.angle = scene.world->JointAngle(0);
  return h;
}

TEST_P(Physics, MotorHoldsAndLiftsALoadBelowItsTorqueLimitAndGivesWayAboveIt) {
  const SimConfig config;
  const double load =
      config.molecube_mass_kg * config.gravity_m_s2 * config.module_size_m / std::sqrt(3.0);
  // Stronger than the load: it holds the angle.
  const Hold strong = HoldLoad(Config(), 1.2 * load, 10);
  Report("motor at 1.2 x the load's torque: joint angle after 10 s", strong.angle, "rad", 0,
         "< 0.01");
  EXPECT_LT(std::abs(strong.angle), 0.01);
  // Stronger than the load at any angle (its largest torque about the
  // diagonal is m g size 2/3, 1.15x the one at assembly): it lifts the
  // load against gravity (negative angles) at its command.
  const Hold lift = HoldLoad(Config(), 1.2 * load, 0.5, -1.0);
  Report("motor at 1.2 x the load's torque, commanded -1 rad/s: angle after 0.5 s", lift.angle,
         "rad", -0.5, "5%");
  EXPECT_NEAR(lift.angle, -0.5, 0.025);
  // Weaker: the load turns the joint with what the motor leaves of
  // gravity's torque, alpha = (torque - limit) / inertia. A DC motor
  // driven backwards at w resists with its line's T (1 + w / w0).
  const Hold weak = HoldLoad(Config(), 0.5 * load, 0.1);
  const double resisting = Config().motor.model == MotorModel::kDcServo
                               ? 0.5 * load * (1 + weak.speed / Config().motor.no_load_speed_rad_s)
                               : 0.5 * load;
  const double expected = (weak.gravity_torque - resisting) / weak.inertia;
  Report("motor at 0.5 x the load's torque: angular acceleration", weak.acceleration, "rad/s^2",
         expected, "5%");
  EXPECT_NEAR(weak.acceleration, expected, 0.05 * expected);
}

// --- Momentum ------------------------------------------------------------------

TEST_P(Physics, ZeroGravityConservesMomentum) {
  RandomCreatureOptions options;
  Rng rng(23);
  for (int trial = 0; trial < 3; ++trial) {
    SimConfig config = Config();
    config.gravity_m_s2 = 0;
    const Genome genome = RandomCreature(12, options, rng);
    Scene scene(genome, config, 1.0);  // far above the ground
    double worst_p = 0, worst_l = 0, scale_p = 0, scale_l = 0;
    const Eigen::Vector3d l0 = scene.AngularMomentum();
    for (int step = 0; step < 600; ++step) {
      for (size_t j = 0; j < scene.layout.joints.size(); ++j) {
        scene.world->SetMotorTarget(
            static_cast<int>(j),
            TargetVelocity(genome.modules[scene.layout.joints[j].module].gene,
                           config.controller.Get<DirectiveSpec>(), step * config.time_step_s));
      }
      scene.world->Step();
      // Scales: the momentum the parts carry one by one.
      double p = 0, l = 0;
      for (int g = 0; g < scene.layout.group_count; ++g) {
        const GroupState s = scene.world->Group(g);
        p += scene.bodies.groups[g].mass * s.linear_velocity.norm();
        l += (scene.Inertia(g) * s.angular_velocity).norm() +
             scene.bodies.groups[g].mass * s.com.cross(s.linear_velocity).norm();
      }
      scale_p = std::max(scale_p, p);
      scale_l = std::max(scale_l, l);
      worst_p = std::max(worst_p, scene.Momentum().norm());
      worst_l = std::max(worst_l, (scene.AngularMomentum() - l0).norm());
    }
    char what[96];
    std::snprintf(what, sizeof what, "zero g, creature %d: |linear momentum| / parts' momentum",
                  trial);
    Report(what, worst_p / scale_p, "", 0, "< 1e-4");
    EXPECT_LT(worst_p, 1e-4 * scale_p);
    // Angular momentum wanders by 10-20% of what the parts carry, at any
    // speed of the motors and with any of Bullet's gyroscopic models: a
    // known limit (docs/simulation.md); the bound catches a solver that
    // makes it grow.
    std::snprintf(what, sizeof what, "zero g, creature %d: |angular momentum change| / parts'",
                  trial);
    Report(what, worst_l / scale_l, "", 0, "< 30%");
    EXPECT_LT(worst_l, 0.3 * scale_l);
  }
}

// --- Still creatures -------------------------------------------------------------

// Random creatures with every amplitude 0, as evolution draws them: they
// must end OK where they began the motion phase, their joints together.
// Not all of them can: a 30-module creature whose motors cannot hold its
// weight settles or folds, as it would (in the articulated tree 3 of the 12
// keep a motor at its torque limit for 30-95% of the steps, and travel
// 0.15-0.31 module, still folding at the end: how far depends on rounding),
// hence the 90th percentile's looser bound. Creep moves the median.
TEST_P(Physics, RandomStillCreaturesStayStill) {
  RandomCreatureOptions options;
  options.passive_fraction = 0.2;
  constexpr int kPerSize = 12;
  for (int modules : {8, 16, 30}) {
    Rng rng(1000 + modules);
    std::vector<double> moved, drift;
    for (int i = 0; i < kPerSize; ++i) {
      const Genome genome = WithoutAmplitude(RandomCreature(modules, options, rng));
      const SimConfig config = Config();
      double final_drift = 0;
      const CreatureLayout layout = BuildLayout(genome, config, 0.001);
      const EvaluationResult r =
          Evaluate(genome, config, 0, [&](int step, const CreatureWorld& world, const Task&) {
            if (step + 1 != config.RestSteps() + config.MotionSteps())
              return;
            for (const Joint& j : layout.joints) {
              final_drift = std::max(final_drift, (world.Group(j.plus_group).pose * j.anchor -
                                                   world.Group(j.minus_group).pose * j.anchor)
                                                      .norm());
            }
          });
      ASSERT_EQ(r.status, EvalStatus::kOk)
          << modules << " modules, creature " << i << ": " << r.reason;
      moved.push_back(std::hypot(*r.FindMetric("dx_modules"), *r.FindMetric("dy_modules")));
      drift.push_back(final_drift);
    }
    char what[96];
    std::snprintf(what, sizeof what, "%d still creatures of %d modules: median travel", kPerSize,
                  modules);
    Report(what, Quantile(moved, 0.5), "module", 0, "< 0.05");
    std::snprintf(what, sizeof what, "%d still creatures of %d modules: 90th percentile travel",
                  kPerSize, modules);
    Report(what, Quantile(moved, 0.9), "module", 0, "< 0.35");
    std::snprintf(what, sizeof what, "%d still creatures of %d modules: largest pivot drift",
                  kPerSize, modules);
    Report(what, *std::max_element(drift.begin(), drift.end()) * 1000, "mm", 0, "< 1 mm");
    EXPECT_LT(Quantile(moved, 0.5), 0.05) << modules << " modules";
    EXPECT_LT(Quantile(moved, 0.9), 0.35) << modules << " modules";
    EXPECT_LT(*std::max_element(drift.begin(), drift.end()), 0.001) << modules << " modules";
  }
}

// The worlds: both Bullet representations as the default was chosen from
// them, and the default. Built with MOLECUBE_PHYSICS_MUJOCO (the
// mujoco_physics_tests binary, label "mujoco", not in the default run):
// MuJoCo at its defaults instead, whose figures are not all within these
// tolerances yet (docs/cross-engine.md).
std::vector<World> Worlds() {
#ifdef MOLECUBE_PHYSICS_MUJOCO
  return {World{"MUJOCO", RepresentationChoice::Of(MujocoSpec{}), SimConfig{}.solver.substeps,
                SimConfig{}.solver_iterations, false}};
#else
  return {World{"RIGID_GROUPS", RepresentationChoice::Of(RigidGroupsSpec{}), 1, 20, true},
          World{"ARTICULATED", RepresentationChoice::Of(ArticulatedSpec{}), 1, 20, true},
          World{"DEFAULT", SimConfig{}.representation, SimConfig{}.solver.substeps,
                SimConfig{}.solver_iterations, false}};
#endif
}

INSTANTIATE_TEST_SUITE_P(Worlds, Physics, ::testing::ValuesIn(Worlds()),
                         [](const ::testing::TestParamInfo<World>& param) {
                           return std::string(param.param.name);
                         });

}  // namespace
}  // namespace molecube::sim
