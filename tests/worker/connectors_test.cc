// Connectors (SimConfig::connectors, worker/sim/connectors.h) in the
// articulated world: when faces capture, what a weld holds, how it lets go,
// and what it does to the energy. Each physics test prints its figure
// beside the analytic one.
#include "worker/sim/connectors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "common/controller.h"
#include "common/controllers/cpg_genes.h"
#include "common/controllers/neural_genes.h"
#include "common/directive.h"
#include "common/lattice.h"
#include "common/random_creature.h"
#include "common/rng.h"
#include "common/task_spec.h"
#include "common/tasks/push_spec.h"
#include "worker/sim/creature_layout.h"
#include "worker/sim/creature_world.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/simulator.h"
#include "worker/sim/world_settings.h"

namespace molecube::sim {
namespace {

// Child masks: bit f for a child on face f (common/lattice.h).
constexpr uint8_t kFrontMask = 1 << kFront, kLeftMask = 1 << kLeft, kRightMask = 1 << kRight;
constexpr double kG = 9.81;

void Report(const char* what, double measured, const char* unit, double expected,
            const char* tolerance) {
  std::printf("[figure] %-58s %12.6g %-6s (expected %.6g, tolerance %s)\n", what, measured, unit,
              expected, tolerance);
}

Module Molecube(uint8_t children = 0) {
  return Module{ModuleType::kMolecube, 0, children, SineGene({{0, 0, 0}, {0, 0, 0}})};
}
Module Passive(uint8_t children = 0) {
  return Module{ModuleType::kPassive, 0, children, {}};
}

SimConfig WithConnectors() {
  SimConfig config;
  config.connectors.enabled = true;
  return config;
}

// A creature in its world, with the boxes the test adds.
struct Scene {
  Scene(const Genome& genome, const SimConfig& c, double lift)
      : config(c),
        layout(BuildLayout(genome, c, lift)),
        bodies(BuildCreatureBodies(layout, c)),
        world(BuildWorld(layout, c)) {}

  int AddBlock(const Eigen::Isometry3d& pose, double mass_kg, double size_modules = 1.0) {
    BoxBody box;
    box.size = Eigen::Vector3d::Constant(size_modules * config.module_size_m);
    box.mass_kg = mass_kg;
    box.pose = pose;
    boxes.push_back(box);
    return world->AddBox(box);
  }
  void Step(int steps = 1) {
    for (int i = 0; i < steps; ++i) {
      for (size_t j = 0; j < layout.joints.size(); ++j)
        world->SetMotorTarget(static_cast<int>(j), 0);
      world->Step();
    }
  }
  // Kinetic plus gravity's potential energy of every body, boxes included (J).
  double Energy() const {
    double e = 0;
    for (int g = 0; g < layout.group_count; ++g) {
      const GroupState s = world->Group(g);
      const GroupBody& body = bodies.groups[static_cast<size_t>(g)];
      const Eigen::Matrix3d r = s.pose.linear() * body.frame.linear();
      const Eigen::Matrix3d inertia = r * body.principal_inertia.asDiagonal() * r.transpose();
      e += 0.5 * body.mass * s.linear_velocity.squaredNorm() +
           0.5 * s.angular_velocity.dot(inertia * s.angular_velocity) +
           body.mass * config.gravity_m_s2 * s.com.z();
    }
    for (int b = 0; b < world->BoxCount(); ++b) {
      const GroupState s = world->Box(b);
      const BoxBody& box = boxes[static_cast<size_t>(b)];
      const Eigen::Matrix3d r = s.pose.linear();
      const Eigen::Matrix3d inertia = r * BoxInertia(box).asDiagonal() * r.transpose();
      e += 0.5 * box.mass_kg * s.linear_velocity.squaredNorm() +
           0.5 * s.angular_velocity.dot(inertia * s.angular_velocity) +
           box.mass_kg * config.gravity_m_s2 * s.com.z();
    }
    return e;
  }
  int Count(WeldCause cause) const {
    const auto& events = world->WeldEvents();
    return static_cast<int>(std::count_if(events.begin(), events.end(), [&](const WeldEvent& e) {
      return e.cause == cause;
    }));
  }
  const Part& PartOf(int module) const {
    return layout
        .parts[static_cast<size_t>(layout.parts_of_module[static_cast<size_t>(module)][0])];
  }

  SimConfig config;
  CreatureLayout layout;
  CreatureBodies bodies;
  std::unique_ptr<CreatureWorld> world;
  std::vector<BoxBody> boxes;
};

Eigen::Isometry3d At(const Eigen::Vector3d& centre) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = centre;
  return pose;
}

// --- Which faces are connectors -----------------------------------------------

TEST(Connectors, EveryFaceWithNoNeighbourIsFreeAndOnlyMolecubesLatch) {
  // A passive root with a molecube on its right face, which has a passive
  // cube on its own right face: 5 + 4 + 5 free faces.
  const Genome genome{{Passive(kRightMask), Molecube(kRightMask), Passive()}};
  const CreatureLayout layout = BuildLayout(genome, SimConfig{}, 0);
  std::vector<int> free_of(3, 0);
  for (const FreeFace& face : layout.free_faces) {
    ++free_of[static_cast<size_t>(face.module)];
    EXPECT_EQ(face.latches, face.module == 1);
    EXPECT_FALSE(face.module == 0 && face.face == kRight);
    EXPECT_FALSE(face.module == 1 && (face.face == kLeft || face.face == kRight));
    EXPECT_FALSE(face.module == 2 && face.face == kLeft);
    // The centre is half a module out along the normal.
    const Eigen::Vector3d centre =
        layout
            .parts[static_cast<size_t>(layout.parts_of_module[static_cast<size_t>(face.module)][0])]
            .module_centre;
    EXPECT_NEAR((face.centre - centre).dot(face.normal), 0.05, 1e-12);
  }
  EXPECT_EQ(free_of, (std::vector<int>{5, 4, 5}));
}

// --- Capture --------------------------------------------------------------------

// A block's face put before a lone molecube's +x face at a random gap,
// tilt and offset, in zero gravity, the molecube latching: it captures
// within the three tolerances and never beyond them (a 10% band around
// each bound is left out, where rounding may go either way).
TEST(Connectors, FacesCaptureWithinTheTolerancesAndNeverBeyond) {
  SimConfig config = WithConnectors();
  config.gravity_m_s2 = 0;
  const double s = config.module_size_m;
  const ConnectorSpec& spec = config.connectors;
  Rng rng(3201);
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const double gap = (rng.UniformReal() * 2 - 1) * 2 * spec.capture_distance_modules * s;
    const double tilt_deg = rng.UniformReal() * 2 * spec.capture_angle_deg;
    const double offset = rng.UniformReal() * 2 * spec.capture_offset_modules * s;
    const double tilt_azimuth = rng.UniformReal() * 2 * M_PI;
    const double offset_azimuth = rng.UniformReal() * 2 * M_PI;
    auto within = [](double value, double bound) {
      return value < 0.9 * bound;
    };
    auto beyond = [](double value, double bound) {
      return value > 1.1 * bound;
    };
    const bool expect_capture = within(std::abs(gap), spec.capture_distance_modules * s) &&
                                within(tilt_deg, spec.capture_angle_deg) &&
                                within(offset, spec.capture_offset_modules * s);
    const bool expect_none = beyond(std::abs(gap), spec.capture_distance_modules * s) ||
                             beyond(tilt_deg, spec.capture_angle_deg) ||
                             beyond(offset, spec.capture_offset_modules * s);
    if (!expect_capture && !expect_none)
      continue;
    Scene scene(Genome{{Molecube()}}, config, 5 * s);
    const Eigen::Vector3d face = scene.PartOf(0).module_centre + Eigen::Vector3d(s / 2, 0, 0);
    // The block's -x face: its centre at the gap along +x and the offset
    // across, its normal tilted from -x by tilt_deg.
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() =
        Eigen::AngleAxisd(tilt_deg * M_PI / 180,
                          Eigen::Vector3d(0, std::cos(tilt_azimuth), std::sin(tilt_azimuth)))
            .toRotationMatrix();
    const Eigen::Vector3d block_face =
        face +
        Eigen::Vector3d(gap, offset * std::cos(offset_azimuth), offset * std::sin(offset_azimuth));
    pose.translation() = block_face + pose.linear() * Eigen::Vector3d(s / 2, 0, 0);
    scene.AddBlock(pose, 0.5);
    scene.world->SetLatch(0, true);
    scene.Step();
    const int captures = scene.Count(WeldCause::kCapture);
    if (expect_capture) {
      ++inside;
      ASSERT_EQ(captures, 1) << "gap " << gap << " tilt " << tilt_deg << " offset " << offset;
      const WeldEvent& event = scene.world->WeldEvents()[0];
      EXPECT_EQ(event.latching, (FaceRef{.module = 0, .face = kRight}));
      EXPECT_EQ(event.other, (FaceRef{.block = 0, .face = kLeft}));
      EXPECT_EQ(event.step, 1);
    } else {
      ++outside;
      ASSERT_EQ(captures, 0) << "gap " << gap << " tilt " << tilt_deg << " offset " << offset;
    }
  }
  std::printf("[figure] %d placements within the tolerances captured, %d beyond them did not\n",
              inside, outside);
  EXPECT_GT(inside, 40);
  EXPECT_GT(outside, 150);
}

TEST(Connectors, NothingCapturesWithoutALatchOrWithConnectorsOff) {
  for (const bool enabled : {false, true}) {
    SimConfig config;
    config.connectors.enabled = enabled;
    config.gravity_m_s2 = 0;
    const double s = config.module_size_m;
    Scene scene(Genome{{Molecube()}}, config, 5 * s);
    scene.AddBlock(At(scene.PartOf(0).module_centre + Eigen::Vector3d(s * 1.02, 0, 0)), 0.5);
    scene.world->SetLatch(0, enabled ? false : true);
    scene.Step(10);
    EXPECT_TRUE(scene.world->WeldEvents().empty()) << "enabled " << enabled;
    EXPECT_TRUE(scene.world->Welds().empty());
  }
}

// The genome with latch values appended that never latch: SINE's window
// and CPG's of length 0 (from a random start), NEURAL's weights all 0 (its
// latch sum is then 0, never > 0).
Genome NeverLatching(const Genome& genome, Rng& rng) {
  Genome latched = genome;
  for (Module& m : latched.modules) {
    if (m.type != ModuleType::kMolecube)
      continue;
    if (genome.controller == "NEURAL") {
      for (int i = 0; i < kNeuralLatchGeneSize; ++i)
        m.gene.push_back(0);
    } else {
      const int starts = genome.controller == "CPG" ? kCpgLatchDivisions : kLatchWindowSteps;
      m.gene.push_back(static_cast<int>(rng.UniformInt(0, starts - 1)));
      m.gene.push_back(0);
    }
  }
  return latched;
}

// Connectors on but never latched change no bit of any evaluation, under
// every controller: the faces are only looked at while a latch is on, and
// NEURAL's new inputs weigh 0.
TEST(Connectors, OnButNeverLatchedTheyChangeNoFitnessBit) {
  for (const char* controller : {"SINE", "NEURAL", "CPG"}) {
    SimConfig off;
    off.controller = ControllerOfName(controller);
    off.rest_s = 1;
    off.motion_s = 3;
    SimConfig on = off;
    on.connectors.enabled = true;
    RandomCreatureOptions options;
    options.controller = off.controller;
    Rng rng(3202);
    for (int i = 0; i < 12; ++i) {
      const Genome genome = RandomCreature(2 + i % 9, options, rng);
      const EvaluationResult a = Evaluate(genome, off);
      const EvaluationResult b = Evaluate(NeverLatching(genome, rng), on);
      ASSERT_EQ(a.status, EvalStatus::kOk) << controller << ": " << a.reason;
      ASSERT_EQ(b.status, EvalStatus::kOk) << controller << ": " << b.reason;
      EXPECT_EQ(*b.FindMetric("captures"), 0);
      EXPECT_EQ(a.fitness, b.fitness) << controller << " creature " << i;
      EXPECT_EQ(a.steps, b.steps);
    }
  }
}

// PUSH's box, a cube put 0.05 module ahead of a lone molecube's front face.
SimConfig BoxAhead(const char* controller) {
  SimConfig config = WithConnectors();
  config.controller = ControllerOfName(controller);
  config.rest_s = 1;
  config.motion_s = 3;
  PushSpec push;
  push.box_width_modules = 1;
  push.gap_modules = 0.05;
  config.task = TaskChoice::Of(push);
  return config;
}

// Each controller's gene for a molecube that latches from the first tick
// and drives its motor at 0: SINE's window open from 0 to the end, CPG's
// whole phase, NEURAL's latch bias > 0.
Gene AlwaysLatching(const std::string& controller) {
  const ControllerChoice spec = ControllerOfName(controller);
  Gene gene;
  for (int i = 0; i < GenesOf(spec).GeneSize(spec); ++i)
    gene.push_back(0);
  if (controller == "SINE") {
    gene.push_back(0);
    gene.push_back(kLatchWindowSteps - 1);
  } else if (controller == "CPG") {
    gene.push_back(0);
    gene.push_back(kCpgLatchDivisions);
  } else {
    for (int i = 0; i < kNeuralLatchGeneSize; ++i)
      gene.push_back(i == kNeuralLatchOutputWeights + kNeuralBias ? 4 : 0);
  }
  return gene;
}

TEST(Connectors, EachControllerLatchesTheBoxItIsToldTo) {
  for (const char* controller : {"SINE", "NEURAL", "CPG"}) {
    Genome genome{{Module{ModuleType::kMolecube, 0, 0, AlwaysLatching(controller)}}};
    genome.controller = controller;
    const EvaluationResult r = Evaluate(genome, BoxAhead(controller));
    ASSERT_EQ(r.status, EvalStatus::kOk) << controller << ": " << r.reason;
    ASSERT_EQ(r.welds.size(), 1u) << controller;
    EXPECT_EQ(r.welds[0].time_s, 0.0) << controller;  // the motion phase's first tick
    EXPECT_EQ(r.welds[0].other, (WeldFace{.block = 0, .face = kBack}));
    EXPECT_EQ(*r.FindMetric("welds_at_end"), 1) << controller;
  }
}

// NEURAL's two connector inputs, each on its own. latch = touching - 1/2
// latches only while its face meets the box: at the first tick with the
// box 0.05 module away, never with it half a module away. latch = 1/2 -
// latched lets go at the tick after each capture and captures again at
// the one after that.
TEST(Connectors, NeuralReadsTouchingAndLatched) {
  const auto network = [](int bias, int touching, int latched) {
    Genome genome{{Module{ModuleType::kMolecube, 0, 0, AlwaysLatching("NEURAL")}}};
    genome.controller = "NEURAL";
    Gene& gene = genome.modules[0].gene;
    const int latch = kNeuralGeneSize + kNeuralLatchOutputWeights;
    gene.set(latch + kNeuralBias, bias);
    gene.set(latch + kNeuralInputs + kNeuralTouching, touching);
    gene.set(latch + kNeuralInputs + kNeuralLatched, latched);
    return genome;
  };
  const Genome when_touching = network(-4, 8, 0);  // weights in steps of 1/8
  const EvaluationResult near = Evaluate(when_touching, BoxAhead("NEURAL"));
  ASSERT_EQ(near.status, EvalStatus::kOk) << near.reason;
  ASSERT_EQ(near.welds.size(), 1u);
  EXPECT_EQ(near.welds[0].time_s, 0.0);
  SimConfig far = BoxAhead("NEURAL");
  PushSpec push = far.task.Get<PushSpec>();
  push.gap_modules = 0.5;
  far.task = TaskChoice::Of(push);
  EXPECT_TRUE(Evaluate(when_touching, far).welds.empty());

  const EvaluationResult r = Evaluate(network(4, 0, -8), BoxAhead("NEURAL"));
  ASSERT_EQ(r.status, EvalStatus::kOk) << r.reason;
  ASSERT_GE(r.welds.size(), 4u);
  const double tick = 1 / 60.0;
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(r.welds[k].cause,
              k % 2 == 0 ? WeldRecord::Cause::kCapture : WeldRecord::Cause::kRelease);
    EXPECT_NEAR(r.welds[k].time_s, static_cast<double>(k) * tick, 1e-12) << "event " << k;
  }
}

// A still SINE molecube before PUSH's box, a cube put 0.05 module ahead
// of its front face, with a latch window of [1 s, 2 s): it captures the
// box's back face at 1 s and lets go at 2 s, and the result carries both
// events and their counts.
TEST(Connectors, ASineLatchWindowCapturesAndReleasesInTheEvaluation) {
  const SimConfig config = BoxAhead("SINE");
  Gene gene = SineGene({{0, 0, 0}, {0, 0, 0}});
  gene.push_back(4);  // from 4 quarter seconds
  gene.push_back(4);  // for 4 of them
  const Genome genome{{Module{ModuleType::kMolecube, 0, 0, gene}}};
  const EvaluationResult r = Evaluate(genome, config);
  ASSERT_EQ(r.status, EvalStatus::kOk) << r.reason;
  ASSERT_EQ(r.welds.size(), 2u);
  EXPECT_EQ(r.welds[0].cause, WeldRecord::Cause::kCapture);
  EXPECT_EQ(r.welds[0].time_s, 1.0);
  EXPECT_EQ(r.welds[0].latching, (WeldFace{.module = 0, .face = kFront}));
  EXPECT_EQ(r.welds[0].other, (WeldFace{.block = 0, .face = kBack}));
  EXPECT_EQ(r.welds[1].cause, WeldRecord::Cause::kRelease);
  EXPECT_NEAR(r.welds[1].time_s, 2.0, 1e-12);
  EXPECT_EQ(*r.FindMetric("captures"), 1);
  EXPECT_EQ(*r.FindMetric("releases"), 1);
  EXPECT_EQ(*r.FindMetric("breaks"), 0);
  EXPECT_EQ(*r.FindMetric("welds_at_end"), 0);
  // Held open to the end, the box is still welded when the motion ends.
  Genome held = genome;
  held.modules[0].gene.set(held.modules[0].gene.size() - 1, kLatchWindowSteps - 1);
  const EvaluationResult h = Evaluate(held, config);
  ASSERT_EQ(h.status, EvalStatus::kOk) << h.reason;
  EXPECT_EQ(*h.FindMetric("welds_at_end"), 1);
  EXPECT_EQ(*h.FindMetric("releases"), 0);
  // The same evaluation again: the same events, bit for bit.
  EXPECT_TRUE(Evaluate(genome, config).SameOutcome(r));
}

// --- What a weld holds ----------------------------------------------------------

// A bridge (passive, molecube, passive) across two pillars, with a block
// hung under the molecube's free bottom face, 5 mm below it. The molecube
// latches from the first step: the weld carries the block's weight m g.
struct Bridge {
  explicit Bridge(double block_kg, const SimConfig& base = WithConnectors())
      : scene(Genome{{Passive(kRightMask), Molecube(kRightMask), Passive()}}, Base(base),
              kPillar * base.module_size_m + 1e-4) {
    const double s = scene.config.module_size_m;
    for (int module : {0, 2}) {
      Eigen::Vector3d centre = scene.PartOf(module).module_centre;
      centre.z() = kPillar * s / 2;
      BoxBody pillar;
      pillar.size = Eigen::Vector3d(s, s, kPillar * s);
      pillar.mass_kg = 50;
      pillar.pose = At(centre);
      scene.boxes.push_back(pillar);
      scene.world->AddBox(pillar);
    }
    start = scene.PartOf(1).module_centre - Eigen::Vector3d(0, 0, s + 0.05 * s);
    block = scene.AddBlock(At(start), block_kg);
    scene.world->SetLatch(1, true);
  }
  static SimConfig Base(SimConfig config) {
    config.motor_max_torque_nm = 50;  // the bridge itself stays rigid
    return config;
  }
  double Drop() const { return start.z() - scene.world->Box(block).com.z(); }

  static constexpr double kPillar = 4;  // modules: the block hangs 3 modules up
  Scene scene;
  Eigen::Vector3d start;
  int block = 0;
};

TEST(Connectors, AHungBlockHoldsBelowTheBreakForceAndFallsAbove) {
  const double limit = WithConnectors().connectors.break_force_n;
  {
    const double mass = 0.6 * limit / kG;
    Bridge bridge(mass);
    bridge.scene.Step(120);  // 2 s
    ASSERT_EQ(bridge.scene.Count(WeldCause::kCapture), 1);
    EXPECT_EQ(bridge.scene.Count(WeldCause::kBreak), 0);
    const std::vector<WeldState> welds = bridge.scene.world->Welds();
    ASSERT_EQ(welds.size(), 1u);
    Report("weld force under a block of 0.6 x limit / g (N)", welds[0].force_n, "N", mass * kG,
           "2%");
    EXPECT_NEAR(welds[0].force_n, mass * kG, 0.02 * mass * kG);
    Report("block's drop over 2 s, held (m)", bridge.Drop(), "m", 0, "< 1 mm");
    EXPECT_LT(std::abs(bridge.Drop()), 1e-3);
  }
  {
    const double mass = 1.4 * limit / kG;
    Bridge bridge(mass);
    bridge.scene.Step(2);
    ASSERT_EQ(bridge.scene.Count(WeldCause::kBreak), 1);
    const WeldEvent& event = bridge.scene.world->WeldEvents().back();
    Report("force a weld broke at under 1.4 x limit / g (N)", event.force_n, "N", limit, "1e-9");
    EXPECT_NEAR(event.force_n, limit, 1e-9 * limit);
    // Free from then on: its velocity changes at g, and nothing recaptures
    // it (the latch tripped).
    const double v0 = bridge.scene.world->Box(bridge.block).linear_velocity.z();
    bridge.scene.Step(10);
    const double dv = v0 - bridge.scene.world->Box(bridge.block).linear_velocity.z();
    Report("block's speed gained 1/6 s after the break (m/s)", dv, "m/s", kG / 6, "1e-6");
    EXPECT_NEAR(dv, kG / 6, 1e-6);
    EXPECT_EQ(bridge.scene.Count(WeldCause::kCapture), 1);
    EXPECT_TRUE(bridge.scene.world->Welds().empty());
  }
}

// The same block as above's heaviest, on top of the bridge's latching
// molecube instead of below it: its weight presses the two faces together,
// which carry it as a contact would (RowSolver::AddWeld's press), so the
// weld holds what would break it from below.
TEST(Connectors, APressedWeldCarriesWhatWouldBreakItPulled) {
  const double limit = WithConnectors().connectors.break_force_n;
  const double mass = 1.4 * limit / kG;
  Bridge bridge(mass);
  const double s = bridge.scene.config.module_size_m;
  // Moved from below the molecube to just above it.
  BoxBody box;
  box.size = Eigen::Vector3d::Constant(s);
  box.mass_kg = mass;
  box.pose = At(bridge.scene.PartOf(1).module_centre + Eigen::Vector3d(0, 0, s + 1e-3 * s));
  bridge.scene.boxes.push_back(box);
  const int top = bridge.scene.world->AddBox(box);
  const double start = bridge.scene.world->Box(top).com.z();
  bridge.scene.Step(120);  // 2 s
  int captured_top = 0;
  for (const WeldState& weld : bridge.scene.world->Welds())
    captured_top += weld.other.block == top;
  ASSERT_EQ(captured_top, 1);
  const double drop = start - bridge.scene.world->Box(top).com.z();
  Report("block of 1.4 x limit / g on a weld, pressing: its drop over 2 s (m)", drop, "m", 0,
         "< 1 mm");
  EXPECT_LT(std::abs(drop), 1e-3);
  // The one below, as heavy, broke its weld; the one on top did not.
  EXPECT_EQ(bridge.scene.Count(WeldCause::kBreak), 1);
  EXPECT_EQ(bridge.scene.world->WeldEvents().back().other.block, bridge.block);
}

TEST(Connectors, AReleasedWeldLetsTheBlockFallFreely) {
  const double mass = 1.0;
  Bridge bridge(mass);
  bridge.scene.Step(60);
  const double held = bridge.Drop();
  bridge.scene.world->SetLatch(1, false);
  const int steps = 12;
  bridge.scene.Step(steps);
  ASSERT_EQ(bridge.scene.Count(WeldCause::kRelease), 1);
  EXPECT_EQ(bridge.scene.world->WeldEvents().back().step, 61);
  EXPECT_TRUE(bridge.scene.world->Welds().empty());
  // From rest, n substeps of h of symplectic Euler fall g h² n (n + 1) / 2.
  const double h = bridge.scene.config.PhysicsStepS();
  const double n = steps * bridge.scene.config.solver.substeps;
  const double exact = kG * h * h * n * (n + 1) / 2;
  Report("block's fall 0.2 s after its release (m)", bridge.Drop() - held, "m", exact, "1e-3");
  EXPECT_NEAR(bridge.Drop() - held, exact, 1e-3 * exact);
}

// A molecube dropped onto a block that rests on the ground, latching: it
// captures the block's top face as it comes within the gap, and stops
// dead. The capture is a perfectly inelastic impact: the energy falls by
// the molecube's kinetic energy and never rises, and the weld's impulse
// is the momentum it stops, no more.
TEST(Connectors, TheEnergyDoesNotRiseAtCapture) {
  SimConfig config = WithConnectors();
  config.connectors.break_force_n = 1e4;  // an impact's force, not a limit's, is measured here
  const double s = config.module_size_m;
  const double fall = 0.3 * s;  // from the gap's edge: 0.24 m/s at capture
  Scene scene(Genome{{Molecube()}}, config, s + 0.1 * s + fall);
  scene.AddBlock(At(Eigen::Vector3d(scene.PartOf(0).module_centre.x(),
                                    scene.PartOf(0).module_centre.y(), s / 2)),
                 1.0);
  scene.world->SetLatch(0, true);
  std::vector<double> energy{scene.Energy()};
  double speed_at_capture = 0, peak_force = 0;
  long capture_step = 0;
  for (int step = 1; step <= 90; ++step) {
    const double speed = std::abs(scene.world->Group(0).linear_velocity.z());
    scene.Step();
    energy.push_back(scene.Energy());
    if (capture_step == 0 && scene.Count(WeldCause::kCapture) == 1) {
      capture_step = step;
      speed_at_capture = speed;
    }
    for (const WeldState& weld : scene.world->Welds())
      peak_force = std::max(peak_force, weld.force_n);
  }
  ASSERT_GT(capture_step, 0);
  EXPECT_EQ(scene.Count(WeldCause::kBreak), 0);
  const double before = energy[static_cast<size_t>(capture_step) - 1];
  const double after = energy[static_cast<size_t>(capture_step)];
  const double kinetic = config.molecube_mass_kg * speed_at_capture * speed_at_capture / 2;
  Report("energy lost at capture (J)", before - after, "J", kinetic, "10%");
  EXPECT_NEAR(before - after, kinetic, 0.1 * kinetic);
  // And it stays lost: no later step brings any of it back.
  const double highest = *std::max_element(energy.begin() + capture_step, energy.end());
  Report("energy regained after capture / energy lost", (highest - after) / kinetic, "", 0, "< 1%");
  EXPECT_LT(highest - after, 0.01 * kinetic);
  // In its first substep the weld stops the molecube (m v) and holds its
  // weight: never more than m v / h + m g. Then it carries the weight
  // alone, the molecube resting on it over the block.
  const double h = config.PhysicsStepS();
  const double weight = config.molecube_mass_kg * kG;
  const double stop = config.molecube_mass_kg * speed_at_capture / h + weight;
  Report("weld's peak force / (m v / h + m g)", peak_force / stop, "", 1, "<= 1");
  EXPECT_LE(peak_force, stop);
  ASSERT_EQ(scene.world->Welds().size(), 1u);
  Report("weld's force at rest (N)", scene.world->Welds()[0].force_n, "N", weight, "1%");
  EXPECT_NEAR(scene.world->Welds()[0].force_n, weight, 0.01 * weight);
}

// A ring of four molecubes (a chain bent round a square, its last module's
// back face against the root's front face) closed by a weld through the
// creature's own joints: four joints cannot move a closed ring of four
// (a loop needs six), so the weld locks it. It holds on the ground while
// two motors drive against it, with the drift bounded.
TEST(Connectors, ALoopClosingWeldHoldsARingWithBoundedDrift) {
  SimConfig config = WithConnectors();
  config.connectors.break_force_n = 1e4;
  config.connectors.break_torque_nm = 1e4;
  // Cells: (0,0,0), right (1,0,0), front (1,1,0), left (0,1,0).
  const Genome ring{{Molecube(kRightMask), Molecube(kFrontMask), Molecube(kLeftMask), Molecube()}};
  Scene scene(ring, config, 0.001);
  scene.world->SetLatch(0, true);
  double drift = 0, turn = 0, force = 0;
  for (int step = 0; step < 300; ++step) {  // 5 s
    for (size_t j = 0; j < scene.layout.joints.size(); ++j)
      scene.world->SetMotorTarget(static_cast<int>(j), j % 2 == 0 ? 2.0 : -2.0);
    scene.world->Step();
    for (const WeldState& weld : scene.world->Welds()) {
      drift = std::max(drift, weld.separation_m);
      turn = std::max(turn, weld.misalignment_rad);
      force = std::max(force, weld.force_n);
    }
  }
  ASSERT_EQ(scene.Count(WeldCause::kCapture), 1);
  const WeldEvent& capture = scene.world->WeldEvents()[0];
  EXPECT_EQ(capture.step, 1);
  EXPECT_EQ(capture.latching, (FaceRef{.module = 0, .face = kFront}));
  EXPECT_EQ(capture.other, (FaceRef{.module = 3, .face = kBack}));
  EXPECT_EQ(scene.world->Welds().size(), 1u);
  const double s = config.module_size_m;
  Report("loop weld's largest drift over 5 s / module", drift / s, "", 0, "< 2e-3");
  Report("loop weld's largest turn over 5 s (rad)", turn, "rad", 0, "< 1e-3");
  std::printf("[figure] loop weld's largest force with the motors against it: %.3g N\n", force);
  EXPECT_LT(drift, 2e-3 * s);
  EXPECT_LT(turn, 1e-3);
  // The three joints in the loop (parallel axes: a closed triangle of
  // them cannot move) stay put; the fourth turns a half with nothing on
  // it, freely, at its command.
  for (int j : {0, 1, 3})
    EXPECT_LT(std::abs(scene.world->JointAngle(j)), 0.05) << "joint " << j;
  EXPECT_GT(std::abs(scene.world->JointAngle(2)), 9.0);
}

}  // namespace
}  // namespace molecube::sim
