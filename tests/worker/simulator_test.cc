// The simulator's contract: a passive block rests, the sample walker walks
// forward, the directive runs on simulated time, results are bitwise
// repeatable, the limits never crash or give NaN, bad genomes are INVALID.
// (The physics itself, still creatures included: physics_test.cc.)
#include "worker/sim/simulator.h"

#include <bit>
#include <cmath>

#include <gtest/gtest.h>

#include "common/genome_file.h"
#include "common/random_creature.h"
#include "common/representations/articulated_spec.h"
#include "common/representations/rigid_groups_spec.h"
#include "common/trials.h"
#include "tests/worker/kind_files.h"

namespace molecube::sim {
namespace {

Genome Example(const std::string& name) {
  return LoadGenomeFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/" + name + ".pbtxt", 30);
}

// The articulated tree with the DC servo, beside the defaults.
SimConfig Articulated() {
  SimConfig c;
  c.representation = RepresentationChoice::Of(ArticulatedSpec{});
  c.motor.model = MotorModel::kDcServo;
  return c;
}

// tests/fixtures/creatures/jammed-29.json: the best of the first generation
// of experiments/paper.pbtxt under the articulated tree in two substeps of
// 10 with the AX-12A's servo. One of its joints wedges between its
// neighbours' faces from about 7 s on; with its contacts' impulses fully
// warm-started, friction and normal raised each other through the jam from
// 1 to 4900 N*s, and at 18.5 s it let go: the creature launched itself 0.8
// m up and flew 7.8 m (fitness 73.2). It must stay where a jammed creature
// stays.
TEST(Simulator, AJammedCreatureDoesNotLaunchItself) {
  SimConfig config = Articulated();
  config.motor.no_load_speed_rad_s = 6.2;
  config.motor.position_gain_per_s = 10;
  config.motor_max_torque_nm = 1.5;
  config.solver.substeps = 2;
  config.solver_iterations = 10;
  const Genome genome = LoadGenomeFile(
      std::string(MOLECUBE_SOURCE_DIR) + "/tests/fixtures/creatures/jammed-29.json", 30);
  ASSERT_EQ(genome.modules.size(), 29u);
  const EvaluationResult r = Evaluate(genome, config);
  ASSERT_EQ(r.status, EvalStatus::kOk) << r.reason;
  EXPECT_LT(std::hypot(*r.FindMetric("dx_modules"), *r.FindMetric("dy_modules")), 5.0)
      << "fitness " << r.fitness;
}

TEST(Simulator, PassiveBlockDroppedAtRestStaysPut) {
  for (const SimConfig& config : {SimConfig{}, Articulated()}) {
    const EvaluationResult r = Evaluate(Example("passive_block"), config);
    ASSERT_EQ(r.status, EvalStatus::kOk) << r.reason;
    EXPECT_LT(std::abs(r.fitness), 0.05);
    EXPECT_LT(std::hypot(*r.FindMetric("dx_modules"), *r.FindMetric("dy_modules")), 0.05);
    EXPECT_EQ(r.steps, 1200u);
  }
}

// Still creatures: tests/worker/physics_test.cc, on random creatures.

TEST(Simulator, SampleWalkerTravelsForward) {
  const EvaluationResult r = Evaluate(Example("walker"), SimConfig{});
  ASSERT_EQ(r.status, EvalStatus::kOk) << r.reason;
  EXPECT_GT(r.fitness, 1.0);
  EXPECT_GT(*r.FindMetric("dy_modules"), 1.0);
}

TEST(Simulator, OneGenomeInTwoFreshWorldsGivesBitwiseEqualResults) {
  RandomCreatureOptions options;
  Rng rng(5);
  std::vector<Genome> genomes = {Example("walker"), RandomCreature(16, options, rng)};
  for (const SimConfig& config : {SimConfig{}, Articulated()}) {
    for (const Genome& g : genomes) {
      const EvaluationResult a = Evaluate(g, config);
      const EvaluationResult b = Evaluate(g, config);
      EXPECT_TRUE(a.SameOutcome(b)) << a.fitness << " vs " << b.fitness;
    }
  }
}

TEST(Simulator, LimitsEndOkOrUnstableNeverNaN) {
  for (const SimConfig& config : {SimConfig{}, Articulated()}) {
    const EvaluationResult r = Evaluate(Example("limits"), config);
    EXPECT_TRUE(r.status == EvalStatus::kOk || r.status == EvalStatus::kUnstable) << r.reason;
    EXPECT_TRUE(std::isfinite(r.fitness));
  }
}

TEST(Simulator, RestHoldsJointsAndMotionFollowsTheDirective) {
  // One molecube spinning at a constant +2 rad/s (frequency 0, phase pi/2).
  Genome g{{Module{ModuleType::kMolecube, 0, 0, SineGene({{16, 0, 32}, {0, 0, 0}})}}};
  SimConfig config;
  double rest_angle = 0, end_angle = 0;
  const EvaluationResult r =
      Evaluate(g, config, 0, [&](int step, const CreatureWorld& world, const Task&) {
        if (step == config.RestSteps() - 1)
          rest_angle = world.JointAngle(0);
        if (step == config.RestSteps() + 59)
          end_angle = world.JointAngle(0);
      });
  ASSERT_EQ(r.status, EvalStatus::kOk) << r.reason;
  EXPECT_LT(std::abs(rest_angle), 0.01);
  // 1 s at 2 rad/s; the angle wraps at pi, so compare as a rotation.
  EXPECT_NEAR(std::remainder(end_angle - 2.0, 2 * M_PI), 0.0, 0.15) << end_angle;
}

// The directive runs on simulated time (tau_s): with half the time step,
// one molecube driven by v(t) = 1 rad/s * sin(pi t / 1 s + pi/2) turns the
// same angle by the same time, the integral of v: sin(pi t) / pi.
TEST(Simulator, DirectiveFollowsSimulatedTimeAtAnyTimeStep) {
  Genome g{{Module{ModuleType::kMolecube, 0, 0, SineGene({{8, 8, 32}, {0, 0, 0}})}}};
  for (double step_s : {1.0 / 60, 1.0 / 120}) {
    SimConfig config;
    config.time_step_s = step_s;
    const int at =
        config.RestSteps() + static_cast<int>(std::lround(0.5 / step_s)) - 1;  // 0.5 s in
    double rest_angle = 0, angle = 0;
    const EvaluationResult r =
        Evaluate(g, config, 0, [&](int step, const CreatureWorld& world, const Task&) {
          if (step == config.RestSteps() - 1)
            rest_angle = world.JointAngle(0);
          if (step == at)
            angle = world.JointAngle(0);
        });
    ASSERT_EQ(r.status, EvalStatus::kOk) << r.reason;
    EXPECT_NEAR(angle - rest_angle, 1.0 / M_PI, 0.03) << "time step " << step_s;
  }
}

// solver.substeps N at time_step_s is N physics steps of time_step_s / N:
// the same physics as that finer step, bit for bit, with the controller at
// the same ticks (random SINE and NEURAL creatures, each trial).
TEST(Simulator, ASubstepIsAPhysicsStepOfItsOwn) {
  for (const char* controller : {"SINE", "NEURAL"}) {
    SimConfig coarse;
    // The rigid groups: the articulated tree holds its rows over the step,
    // and the servo's position loop runs once per time_step_s.
    coarse.representation = RepresentationChoice::Of(RigidGroupsSpec{});
    coarse.motor.position_gain_per_s = 0;
    coarse.controller = ControllerOfName(controller);
    coarse.rest_s = 0.5;
    coarse.motion_s = 1;
    coarse.solver.substeps = 4;
    coarse.solver_iterations = 5;
    coarse.trials.count = 2;
    coarse.trials.friction_range = 0.05;
    SimConfig fine = coarse;
    fine.solver.substeps = 1;
    fine.time_step_s = coarse.time_step_s / 4;
    EXPECT_EQ(coarse.PhysicsStepS(), fine.PhysicsStepS());
    RandomCreatureOptions options;
    options.limits = {4, 10, 4};
    options.controller = coarse.controller;
    Rng rng(91);
    for (int i = 0; i < 4; ++i) {
      const Genome genome = RandomCreature(4 + 2 * i, options, rng);
      const EvaluationResult a = EvaluateTrials(genome, coarse);
      const EvaluationResult b = EvaluateTrials(genome, fine);
      ASSERT_EQ(a.status, EvalStatus::kOk) << a.reason;
      EXPECT_EQ(std::bit_cast<uint64_t>(a.fitness), std::bit_cast<uint64_t>(b.fitness))
          << "creature " << i << ": " << a.fitness << " against " << b.fitness;
    }
  }
  SimConfig many;
  many.solver.substeps = 65;
  EXPECT_NE(SimConfigError(many).find("solver.substeps = 65"), std::string::npos);
}

TEST(Simulator, TheRetiredMultibodyRepresentationIsRefusedWithTheReason) {
  SimConfig config;
  config.representation = RepresentationOfName("MULTIBODY");
  EXPECT_NE(SimConfigError(config).find("MULTIBODY is retired"), std::string::npos);
  const EvaluationResult r = Evaluate(Example("walker"), config);
  EXPECT_EQ(r.status, EvalStatus::kInvalid);
  EXPECT_NE(r.reason.find("MULTIBODY is retired"), std::string::npos) << r.reason;
}

// The representations register themselves, settings and world, from files
// that are linked whole: one kind per settings file of
// common/representations/ (rigid_groups_spec.cc is RIGID_GROUPS), each
// with its world, in which the walker runs; a choice made by name equals
// the default's.
TEST(Simulator, EveryRepresentationIsRegisteredWithItsWorld) {
  EXPECT_EQ(RepresentationKindNames(), KindsOfSettingsFiles("common/representations"));
  SimConfig config;
  config.rest_s = 0.5;
  config.motion_s = 1.0;
  for (const std::string& name : RepresentationKindNames()) {
    config.representation = RepresentationOfName(name);
    EXPECT_EQ(SimConfigError(config), "") << name;
    EXPECT_EQ(Evaluate(Example("walker"), config).status, EvalStatus::kOk) << name;
  }
  config.representation = RepresentationOfName(SimConfig{}.representation.kind());
  EXPECT_EQ(config.representation, SimConfig{}.representation);
  SimConfig unknown;
  unknown.representation = RepresentationOfName("ODE");
  const std::string error = SimConfigError(unknown);
  EXPECT_NE(error.find("representation = \"ODE\" is not a registered representation ("),
            std::string::npos)
      << error;
  for (const char* name : {"ARTICULATED", "RIGID_GROUPS"})
    EXPECT_NE(error.find(name), std::string::npos) << error;
}

TEST(Simulator, InvalidGenomeIsAnInvalidResultWithItsReason) {
  Genome g = Example("walker");
  g.modules[1].gene.set(0, 99);  // term 0's amplitude
  const EvaluationResult r = Evaluate(g, SimConfig{});
  EXPECT_EQ(r.status, EvalStatus::kInvalid);
  EXPECT_NE(r.reason.find("directive_out_of_range"), std::string::npos) << r.reason;
  EXPECT_EQ(r.steps, 0u);
}

TEST(Simulator, StabilityGuardReportsUnstable) {
  SimConfig config;
  config.max_speed_m_s = 0.01;  // any real motion is "too fast"
  const EvaluationResult r = Evaluate(Example("walker"), config);
  EXPECT_EQ(r.status, EvalStatus::kUnstable);
  EXPECT_NE(r.reason.find("speed"), std::string::npos) << r.reason;
  EXPECT_EQ(r.fitness, 0.0);
}

// Robust fitness: trial k is the nominal physics with trial k's friction,
// torque, masses, slope and rest angles; trial 0 is the nominal physics.
TEST(Simulator, ATrialIsTheNominalPhysicsWithItsPerturbation) {
  const Genome walker = Example("walker");
  SimConfig robust;
  robust.rest_s = 2;
  robust.motion_s = 5;
  robust.trials.count = 3;
  robust.trials.seed = 9;
  robust.trials.friction_range = 0.1;
  robust.trials.torque_range = 0.1;
  SimConfig nominal = robust;
  nominal.trials = TrialSpec{};
  const EvaluationResult zero = Evaluate(walker, robust, 0);
  ASSERT_EQ(zero.status, EvalStatus::kOk) << zero.reason;
  EXPECT_TRUE(zero.SameOutcome(Evaluate(walker, nominal)));
  std::vector<EvaluationResult> trials{zero};
  for (int k = 1; k < 3; ++k) {
    SimConfig by_hand = TrialConfig(robust, DrawTrial(robust, k));
    by_hand.trials = TrialSpec{};
    const EvaluationResult trial = Evaluate(walker, robust, k);
    EXPECT_TRUE(trial.SameOutcome(Evaluate(walker, by_hand))) << "trial " << k;
    EXPECT_NE(trial.fitness, zero.fitness) << "trial " << k;
    trials.push_back(trial);
  }
  const EvaluationResult all = EvaluateTrials(walker, robust);
  EXPECT_EQ(all.fitness, (trials[0].fitness + trials[1].fitness + trials[2].fitness) / 3);
  ASSERT_EQ(all.trials.size(), 3u);
  for (int k = 0; k < 3; ++k)
    EXPECT_TRUE(all.trials[k].SameOutcome(trials[k]));
  // The masses, the slope and the rest angles each change the outcome.
  for (auto set : {+[](TrialSpec& t) {
                     t.mass_range = 0.1;
                   },
                   +[](TrialSpec& t) {
                     t.tilt_deg = 2;
                   },
                   +[](TrialSpec& t) {
                     t.rest_angle_deg = 5;
                   }}) {
    SimConfig other = robust;
    other.trials.friction_range = other.trials.torque_range = 0;
    set(other.trials);
    EXPECT_NE(Evaluate(walker, other, 1).fitness, zero.fitness);
    EXPECT_TRUE(Evaluate(walker, other, 0).SameOutcome(zero));
  }
  const EvaluationResult outside = Evaluate(walker, robust, 3);
  EXPECT_EQ(outside.status, EvalStatus::kInvalid);
  EXPECT_NE(outside.reason.find("trial 3 is outside [0, 3)"), std::string::npos) << outside.reason;
}

}  // namespace
}  // namespace molecube::sim
