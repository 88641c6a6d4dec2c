// The controller seam, runtime side: a toy controller defined here and
// registered on both sides runs a creature with no other change; NEURAL and
// CPG follow their equations on hand-made creatures; the sensors read what
// the world does; the molecube tree looks through passive modules; NEURAL
// and CPG evaluations are deterministic.
#include "worker/sim/controller.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "common/controller.h"
#include "common/controllers/cpg_genes.h"
#include "common/controllers/neural_genes.h"
#include "common/directive.h"
#include "common/hash.h"
#include "common/lattice.h"
#include "common/portable_math.h"
#include "common/random_creature.h"
#include "common/representations/articulated_spec.h"
#include "common/representations/rigid_groups_spec.h"
#include "common/validity.h"
#include "master/evolution/operators.h"
#include "tests/worker/kind_files.h"
#include "worker/sim/controllers/molecube_tree.h"
#include "worker/sim/simulator.h"

namespace molecube::sim {
namespace {

// --- A fourth controller, in this file alone: every joint turns at a
// constant velocity, its gene's one value in rad/s.
struct ToySpec {
  static constexpr const char* kKind = "TOY";
  friend bool operator==(const ToySpec&, const ToySpec&) = default;
};

class ToyGenes final : public ControllerGenes {
 public:
  int GeneSize(const ControllerChoice&) const override { return 1; }
  ValueRange Range(int, const ControllerChoice&) const override { return {-4, 4}; }
  std::string ValueName(int, const ControllerChoice&) const override { return "velocity"; }
  std::string SpecError(const ControllerChoice&) const override { return ""; }
  double MaxTargetVelocity(const ControllerChoice&) const override { return 4; }
};

class ToyController final : public Controller {
 public:
  ToyController(const Genome& genome, const CreatureLayout& layout) {
    for (const Joint& joint : layout.joints)
      velocity_.push_back(genome.modules[static_cast<size_t>(joint.module)].gene[0]);
  }
  void Targets(const Sensors&, std::span<double> targets) override {
    for (size_t j = 0; j < velocity_.size(); ++j)
      targets[j] = velocity_[j];
  }

 private:
  std::vector<double> velocity_;
};

const ToyGenes kToyGenes;

void RegisterToy() {
  RegisterControllerKind(
      {.name = ToySpec::kKind, .hash_id = 200, .genes = &kToyGenes, .defaults = [] {
         return ControllerChoice::Of(ToySpec{});
       }});
  RegisterControllerRuntime(ToySpec::kKind,
                            [](const Genome& g, const CreatureLayout& layout, const SimConfig&) {
                              return std::make_unique<ToyController>(g, layout);
                            });
}

TEST(ToyController, RegisteredInOneFileItEvolvesAndRuns) {
  RegisterToy();
  SimConfig config;
  config.controller = ControllerChoice::Of(ToySpec{});
  config.motion_s = 1.0;
  ASSERT_EQ(SimConfigError(config), "");

  // Random creatures and every operator work through the seam.
  const RandomCreatureOptions options{{2, 8, 4}, config.controller, 0.2};
  OperatorContext ctx;
  ctx.limits = options.limits;
  ctx.controller = config.controller;
  Rng rng(5);
  for (int i = 0; i < 50; ++i) {
    const Genome a = RandomCreature(options, rng);
    const Genome b = RandomCreature(options, rng);
    ASSERT_TRUE(CheckGenome(a, options.limits, config.controller).ok());
    for (int op = 0; op < kOperatorCount; ++op) {
      if (const Child child = ApplyOperator(OperatorAt(op), a, b, ctx, rng)) {
        ASSERT_TRUE(CheckGenome(*child, options.limits, config.controller).ok())
            << OperatorName(OperatorAt(op));
      }
    }
    ASSERT_NE(GenomeHash(a), GenomeHash(b));
  }

  // One molecube at +3 rad/s turns 3 rad in its second of motion.
  Genome spinner{{Module{}}, ToySpec::kKind};
  spinner.modules[0].gene = Gene{3};
  double rest = 0, end = 0;
  const EvaluationResult r =
      Evaluate(spinner, config, 0, [&](int step, const CreatureWorld& w, const Task&) {
        if (step == config.RestSteps() - 1)
          rest = w.JointAngle(0);
        if (step == config.RestSteps() + config.MotionSteps() - 1)
          end = w.JointAngle(0);
      });
  ASSERT_EQ(r.status, EvalStatus::kOk) << r.reason;
  EXPECT_NEAR(std::remainder(end - rest - 3.0, 2 * std::numbers::pi), 0.0, 0.15);
}

// Every controller kind has its runtime, each from its own file: the static
// link kept them all.
TEST(Controllers, EveryBuiltInControllerIsRegisteredWithItsRuntime) {
  const std::vector<std::string> kinds = KindsOfSettingsFiles("common/controllers", "_genes.cc");
  EXPECT_EQ(KindsOfSettingsFiles("worker/sim/controllers", "_controller.cc"), kinds);
  for (const std::string& kind : kinds) {
    EXPECT_NE(FindControllerKind(kind), nullptr) << kind;
    EXPECT_NE(FindControllerRuntime(kind), nullptr) << kind;
  }
}

// --- Hand-made cases of the built-in controllers.

// A chain of molecubes along +y (each on its parent's front face).
Genome Chain(int n, const std::string& type, const Gene& gene) {
  Genome g;
  g.controller = type;
  for (int i = 0; i < n; ++i) {
    Module m;
    m.child_mask = i + 1 < n ? 1u << kFront : 0;
    m.gene = gene;
    g.modules.push_back(m);
  }
  return g;
}

// The targets the controller asks for over `steps` motion steps of a world
// that does not move (no physics step between): the controller alone.
std::vector<std::vector<double>> TargetsOf(const Genome& genome, const SimConfig& config,
                                           int steps) {
  const PreparedCreature creature = Prepare(genome, config);
  const std::unique_ptr<Controller> controller = MakeController(genome, creature.layout, config);
  const Eigen::Vector3d gravity = GravityDirection(config);
  std::vector<std::vector<double>> out;
  for (int s = 0; s < steps; ++s) {
    std::vector<double> targets(creature.layout.joints.size());
    const Sensors sensors(creature.layout, *creature.world, gravity, s * config.time_step_s);
    controller->Targets(sensors, targets);
    out.push_back(targets);
  }
  return out;
}

Gene NeuralGene(std::initializer_list<std::pair<int, int>> weights) {
  Gene gene;
  for (int i = 0; i < kNeuralGeneSize; ++i)
    gene.push_back(0);
  for (auto [index, steps] : weights)
    gene.set(index, steps);
  return gene;
}

constexpr int kMotor = int{kNeuralMotorOutput} * int{kNeuralInputs};
constexpr int kMessage = int{kNeuralMessageOutput} * int{kNeuralInputs};

TEST(NeuralController, TheMotorIsTheSoftsignOfItsWeightedInputs) {
  SimConfig config;
  config.controller = ControllerOfName("NEURAL");
  // Bias weight 8 steps = 1.0; the joint is at angle 0, so cos = 1 adds
  // weight 4 steps = 0.5: the motor sum is 1.5, softsign 0.6, times 8 rad/s.
  const Genome g =
      Chain(1, "NEURAL", NeuralGene({{kMotor + kNeuralBias, 8}, {kMotor + kNeuralCosAngle, 4}}));
  const auto targets = TargetsOf(g, config, 1);
  EXPECT_DOUBLE_EQ(targets[0][0], 8.0 * 1.5 / 2.5);
}

TEST(NeuralController, AMessageReachesTheChildOneStepLater) {
  SimConfig config;
  config.controller = ControllerOfName("NEURAL");
  config.controller.Get<NeuralSpec>().clock_period_s = 0;
  // Every module: message = softsign(1.0 * bias) = 0.5; motor = 1.0 * the
  // parent's last message. The root has no parent: its motor stays 0. The
  // child hears 0 at the first step, then 0.5: 8 * softsign(0.5) = 8/3.
  const Genome g = Chain(
      2, "NEURAL", NeuralGene({{kMessage + kNeuralBias, 8}, {kMotor + kNeuralParentMessage, 8}}));
  const auto targets = TargetsOf(g, config, 3);
  EXPECT_EQ(targets[0][0], 0.0);
  EXPECT_EQ(targets[0][1], 0.0);
  EXPECT_EQ(targets[1][0], 0.0);
  EXPECT_DOUBLE_EQ(targets[1][1], 8.0 / 3.0);
  EXPECT_DOUBLE_EQ(targets[2][1], 8.0 / 3.0);
}

TEST(NeuralController, TheClockDrivesAGaitWithNoOtherInput) {
  SimConfig config;
  config.controller = ControllerOfName("NEURAL");
  config.controller.Get<NeuralSpec>().clock_period_s = 2.0;
  const Genome g = Chain(1, "NEURAL", NeuralGene({{kMotor + kNeuralClockSin, 8}}));
  const auto targets = TargetsOf(g, config, 61);
  for (int s : {0, 15, 30, 45, 60}) {
    const double t = s * config.time_step_s;  // as the loop computes it
    const double clock = portable::Sin(2.0 * std::numbers::pi * t / 2.0);
    EXPECT_DOUBLE_EQ(targets[static_cast<size_t>(s)][0], 8.0 * clock / (1 + std::abs(clock))) << s;
  }
}

TEST(CpgController, AnUncoupledOscillatorRunsAtItsFrequency) {
  SimConfig config;
  config.controller = ControllerOfName("CPG");
  Gene osc;
  for (int v : {16, 8, 0, 0, 0})  // A = 2 rad/s, omega = pi rad/s, no coupling, no feedback
    osc.push_back(v);
  const Genome g = Chain(1, "CPG", osc);
  const auto targets = TargetsOf(g, config, 31);
  // Euler with a constant rate is exact: phi(s) = s dt pi.
  for (int s : {0, 10, 30}) {
    EXPECT_NEAR(targets[static_cast<size_t>(s)][0],
                2.0 * std::sin(s * config.time_step_s * std::numbers::pi), 1e-12)
        << s;
  }
}

TEST(CpgController, CoupledOscillatorsLockAtTheirLag) {
  SimConfig config;
  config.controller = ControllerOfName("CPG");
  // Same frequency, coupling 2 rad/s, lag 4 of 16 divisions = pi/2: the
  // child settles a quarter period behind its parent.
  Gene osc;
  for (int v : {16, 8, 8, 4, 0})
    osc.push_back(v);
  const Genome g = Chain(2, "CPG", osc);
  const auto targets = TargetsOf(g, config, 1200);
  // At the end, child(t) = parent(t - a quarter period): compare with the
  // parent's target 30 steps (1/4 of 2 s at 60 Hz) earlier.
  for (int s = 1100; s < 1200; s += 7) {
    EXPECT_NEAR(targets[static_cast<size_t>(s)][1], targets[static_cast<size_t>(s - 30)][0], 0.02)
        << s;
  }
}

// --- Sensors and the molecube tree.

TEST(Sensors, ReadTheWorld) {
  for (RepresentationChoice representation : {RepresentationChoice::Of(RigidGroupsSpec{})}) {
    SimConfig config;
    config.representation = representation;
    const Genome g = Chain(2, "SINE", SineGene({{16, 0, 32}, {0, 0, 0}}));
    PreparedCreature creature = Prepare(g, config);
    // At assembly, resting: gravity is straight down in every module's axes.
    const Eigen::Vector3d gravity = GravityDirection(config);
    const Sensors at_rest(creature.layout, *creature.world, gravity, 0);
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR((at_rest.Gravity(j) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-6);
      EXPECT_EQ(at_rest.TaskSensors(j)[0], 0.0);
    }
    // Driven: the joint velocity is what the angle does between steps.
    for (int step = 0; step < 30; ++step) {
      creature.world->SetMotorTarget(0, 2.0);
      creature.world->SetMotorTarget(1, -1.0);
      creature.world->Step();
    }
    const double before = creature.world->JointAngle(0);
    const double velocity = Sensors(creature.layout, *creature.world, gravity, 0).JointVelocity(0);
    creature.world->SetMotorTarget(0, 2.0);
    creature.world->SetMotorTarget(1, -1.0);
    creature.world->Step();
    const double after = creature.world->JointAngle(0);
    EXPECT_NEAR(velocity, (after - before) / config.time_step_s, 0.2);
    EXPECT_NEAR(velocity, 2.0, 0.3);
  }
}

TEST(MolecubeTree, LooksThroughPassiveModules) {
  // molecube 0 -front-> passive 1 -front-> molecube 2, and molecube 0 -up-> molecube 3.
  Genome g;
  Module root;
  root.child_mask = (1u << kFront) | (1u << kUp);
  root.gene = SineGene({{0, 0, 0}, {0, 0, 0}});
  Module passive;
  passive.type = ModuleType::kPassive;
  passive.child_mask = 1u << kFront;
  Module leaf;
  leaf.gene = root.gene;
  g.modules = {root, passive, leaf, leaf};
  SimConfig config;
  ASSERT_TRUE(CheckGenome(g, config.Limits(), config.controller).ok());
  const PreparedCreature creature = Prepare(g, config);
  const MolecubeTree tree = BuildMolecubeTree(g, creature.layout);
  ASSERT_EQ(tree.parent.size(), 3u);  // joints: modules 0, 2, 3
  EXPECT_EQ(tree.parent[0], -1);
  EXPECT_EQ(tree.parent[1], 0);
  EXPECT_EQ(tree.parent[2], 0);
  EXPECT_EQ(tree.children[0][kFront], std::vector<int>{1});
  EXPECT_EQ(tree.children[0][kUp], std::vector<int>{2});
  EXPECT_TRUE(tree.children[1][kFront].empty());
}

TEST(Controllers, NeuralAndCpgEvaluationsAreBitwiseRepeatable) {
  for (const std::string type : {"NEURAL", "CPG"}) {
    SimConfig config;
    config.controller = ControllerOfName(type);
    config.motion_s = 4;
    const RandomCreatureOptions options{{3, 10, 4}, config.controller, 0.2};
    Rng rng(9);
    for (int i = 0; i < 6; ++i) {
      const Genome g = RandomCreature(options, rng);
      const EvaluationResult first = Evaluate(g, config);
      const EvaluationResult second = Evaluate(g, config);
      ASSERT_EQ(first.status, EvalStatus::kOk) << first.reason;
      ASSERT_TRUE(first.SameOutcome(second)) << type << " creature " << i;
    }
  }
}

}  // namespace
}  // namespace molecube::sim
