// The DC_SERVO motor (MotorSpec) against its closed form. A molecube on a
// base too heavy to turn drives its free half, a known inertia I, in zero
// gravity. At full voltage the torque-speed line T (1 - w / w0) gives
//   w(t) = w0 (1 - exp(-t / tau)),  tau = I w0 / T,
// and a command below w0 is met as the curve reaches it and then held. The
// motor is solved with the joints, exactly (rigid groups), or as a bounded
// row with the back-EMF implicit in the joint-space mass (the articulated
// tree): the same curve at any number of solver iterations. Both
// representations run every test.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "common/directive.h"
#include "common/representations/articulated_spec.h"
#include "common/representations/rigid_groups_spec.h"
#include "worker/sim/creature_layout.h"
#include "worker/sim/creature_world.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/servo_loop.h"

namespace molecube::sim {
namespace {

// A passive base with one molecube on its right face, nothing past it.
Genome Rig() {
  constexpr uint8_t kRight = 1 << 5;
  const Gene gene = SineGene({{0, 0, 0}, {0, 0, 0}});
  return Genome{
      {Module{ModuleType::kPassive, 0, kRight, {}}, Module{ModuleType::kMolecube, 0, 0, gene}}};
}

struct Curve {
  double inertia = 0;              // of the free half about the axis (kg m^2)
  std::vector<double> times;       // s, at the end of each step
  std::vector<double> velocities;  // joint velocity (rad/s)
};

// The joint velocity under `command` for `seconds`, with the stall torque
// chosen so that tau = time_constant_s.
Curve Drive(RepresentationChoice representation, double command, double seconds,
            double time_constant_s, int iterations) {
  SimConfig config;
  config.representation = representation;
  config.gravity_m_s2 = 0;
  config.passive_mass_kg = 1000;  // the base: its turn is I / I_base ~ 1e-4 of the half's
  config.self_collision = false;
  config.solver_iterations = iterations;
  config.motor.model = MotorModel::kDcServo;
  const CreatureLayout layout = BuildLayout(Rig(), config, 1.0);
  const CreatureBodies bodies = BuildCreatureBodies(layout, config);
  const Joint& joint = layout.joints[0];
  const int free_group = joint.plus_group == 0 ? joint.minus_group : joint.plus_group;
  const GroupBody& half = bodies.groups[static_cast<size_t>(free_group)];
  const Eigen::Matrix3d r = half.frame.linear();
  const Eigen::Matrix3d inertia = r * half.principal_inertia.asDiagonal() * r.transpose();
  const Eigen::Vector3d offset = half.frame.translation() - joint.anchor;
  Curve curve;
  curve.inertia =
      joint.axis.dot(inertia * joint.axis) + half.mass * offset.cross(joint.axis).squaredNorm();
  config.motor_max_torque_nm = curve.inertia * config.motor.no_load_speed_rad_s / time_constant_s;
  const std::unique_ptr<CreatureWorld> world = BuildWorld(layout, config);
  const int steps = static_cast<int>(std::lround(seconds / config.time_step_s));
  for (int step = 0; step < steps; ++step) {
    world->SetMotorTarget(0, command);
    world->Step();
    curve.times.push_back((step + 1) * config.time_step_s);
    curve.velocities.push_back(world->JointVelocity(0));
  }
  return curve;
}

// The closed form: full voltage towards the command's sign until the
// command is reached (or forever, past w0).
double Exact(double command, double t, double w0, double tau) {
  const double full = std::copysign(w0, command) * (1 - std::exp(-t / tau));
  return std::abs(full) < std::abs(command) ? full : command;
}

class DcServo : public ::testing::TestWithParam<RepresentationChoice> {};

TEST_P(DcServo, FollowsTheTorqueSpeedLineAtAnyIterationCount) {
  const SimConfig defaults;
  const double w0 = defaults.motor.no_load_speed_rad_s;
  constexpr double kTau = 1.0;  // 60 steps: the curve, not the step, is what is measured
  for (const double command : {2 * w0, -0.5 * w0, 0.25 * w0}) {
    const double steady = std::min(std::abs(command), w0);
    std::vector<double> first;
    for (const int iterations : {10, 20, 80}) {
      const Curve curve = Drive(GetParam(), command, 5 * kTau, kTau, iterations);
      double worst = 0;
      for (size_t k = 0; k < curve.times.size(); ++k)
        worst = std::max(worst,
                         std::abs(curve.velocities[k] - Exact(command, curve.times[k], w0, kTau)));
      std::printf(
          "[figure] DC servo, command %5.2f rad/s, %2d iterations: max |w - w_exact| "
          "%.3g rad/s = %.3f%% of %.2f (tolerance 1%%)\n",
          command, iterations, worst, 100 * worst / steady, steady);
      EXPECT_LE(worst, 0.01 * steady)
          << "command " << command << ", " << iterations << " iterations";
      // The solve is exact: more iterations change the curve by rounding only.
      if (first.empty())
        first = curve.velocities;
      for (size_t k = 0; k < first.size(); ++k)
        ASSERT_NEAR(curve.velocities[k], first[k], 1e-4 * steady)
            << "step " << k << ", " << iterations << " iterations against 10";
    }
  }
}

TEST_P(DcServo, AStiffMotorOnASmallInertiaIsStableAndMeetsItsCommandInOneStep) {
  // The molecube's own half and its 4.85 N*m: tau is well under a step. The
  // implicit line must neither ring nor overshoot.
  SimConfig config;
  config.representation = GetParam();
  config.gravity_m_s2 = 0;
  config.passive_mass_kg = 1000;
  config.motor.model = MotorModel::kDcServo;
  const CreatureLayout layout = BuildLayout(Rig(), config, 1.0);
  const std::unique_ptr<CreatureWorld> world = BuildWorld(layout, config);
  for (int step = 0; step < 60; ++step) {
    const double command = step < 30 ? 3.0 : -3.0;
    world->SetMotorTarget(0, command);
    world->Step();
    EXPECT_NEAR(world->JointVelocity(0), command, 1e-3) << "step " << step;
  }
}

// The position loop (servo_loop.h) on the rig: a command of twice w0 for
// 0.25 s leaves the joint behind the command's integral (0.5 rad), since
// the line caps it at w0; then a command of 0. A velocity servo stops
// where it got to; with the loop the joint makes the lag up, and ends at
// the integral of its commands. Every joint is driven through the loop as
// the simulator drives it, once per step.
TEST_P(DcServo, ThePositionLoopMakesUpWhatTheLineLeftBehind) {
  for (const double gain : {0.0, 10.0}) {
    SimConfig config;
    config.representation = GetParam();
    config.gravity_m_s2 = 0;
    config.passive_mass_kg = 1000;
    config.self_collision = false;
    config.motor.model = MotorModel::kDcServo;
    config.motor.no_load_speed_rad_s = 1;
    config.motor.position_gain_per_s = gain;
    const CreatureLayout layout = BuildLayout(Rig(), config, 1.0);
    const std::unique_ptr<CreatureWorld> world = BuildWorld(layout, config);
    ServoLoop servo(config.motor);
    servo.Start({world->JointAngle(0)});
    const double start = world->JointAngle(0);
    double integral = 0, worst_lag = 0;
    for (int step = 0; step < 120; ++step) {
      const double command = step < 15 ? 2.0 : 0.0;
      world->SetMotorTarget(0, servo.Target(0, command, world->JointAngle(0), config.time_step_s));
      world->Step();
      integral += command * config.time_step_s;
      worst_lag = std::max(worst_lag, integral - (world->JointAngle(0) - start));
    }
    const double end = world->JointAngle(0) - start;
    std::printf(
        "[figure] DC servo at w0 = 1 rad/s, 2 rad/s for 0.25 s, position gain %4.1f/s: angle "
        "after 2 s %.4f rad (the commands' integral 0.5; largest lag %.3f rad)\n",
        gain, end, worst_lag);
    if (gain == 0) {
      EXPECT_LT(end, 0.4) << "the velocity servo keeps its lag";
    } else {
      EXPECT_NEAR(end, integral, 0.005) << "the loop makes its lag up";
      EXPECT_GT(worst_lag, 0.1) << "the line did leave the joint behind";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Representations, DcServo,
                         ::testing::Values(RepresentationChoice::Of(RigidGroupsSpec{}),
                                           RepresentationChoice::Of(ArticulatedSpec{})),
                         [](const ::testing::TestParamInfo<RepresentationChoice>& param) {
                           return param.param.kind();
                         });

}  // namespace
}  // namespace molecube::sim
