// BUILD (worker/sim/tasks/build_task.h): known answers on scripted worlds
// (a block set by hand on its slot is placed, one turned beyond the
// tolerance, never latched or still welded is not; the stages advance in
// order, one per step, and the fitness runs through them without a jump
// but an event's), the cube's symmetries over random turns, bad settings
// refused by field, and the task in the real world: a still chain that
// latches the block ahead of it, and random creatures repeatable bit for
// bit.
#include "worker/sim/tasks/build_task.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "common/directive.h"
#include "common/genome_file.h"
#include "common/random_creature.h"
#include "common/rng.h"
#include "common/sim_config.h"
#include "tests/worker/scripted_world.h"
#include "worker/sim/creature_layout.h"
#include "worker/sim/simulator.h"
#include "worker/sim/tasks/target_task.h"

namespace molecube::sim {
namespace {

constexpr double kPi = std::numbers::pi;

double MetricOf(const std::vector<Metric>& metrics, const std::string& name) {
  for (const Metric& m : metrics) {
    if (m.name == name)
      return m.value;
  }
  ADD_FAILURE() << "no metric " << name;
  return NAN;
}

SimConfig BuildConfig(const BuildSpec& spec = {}) {
  SimConfig config;
  config.task = TaskChoice::Of(spec);
  config.connectors.enabled = true;
  return config;
}

// One molecube at the origin: its front (+y) face at y = s / 2.
Genome Single() {
  return LoadGenomeFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/single.pbtxt", 30);
}

Eigen::Matrix3d Yaw(double deg) {
  return Eigen::AngleAxisd(deg * kPi / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

TEST(Build, TheBlockStandsAheadOfTheCreatureAndItsSlotBesideIt) {
  const SimConfig config = BuildConfig();
  const double s = config.module_size_m;
  const CreatureLayout layout = BuildLayout(Single(), config, 0.0);
  ScriptedWorld world;
  std::unique_ptr<Task> task = MakeTask(config, 0);
  task->Begin(layout, world);
  ASSERT_EQ(world.BoxCount(), 1);
  // distance_modules (1) ahead of the front, on the ground.
  EXPECT_LT((world.boxes[0].pose.translation() - Eigen::Vector3d(0, 1.5 * s, 0.5 * s)).norm(),
            1e-12);
  EXPECT_LT((world.boxes[0].size - Eigen::Vector3d::Constant(s)).norm(), 1e-12);
  EXPECT_EQ(world.boxes[0].mass_kg, BuildSpec{}.block_mass_kg);
  // Its slot, a ghost for the viewer, beside it; the block not placed.
  const std::vector<GoalSlot> slots = task->GoalSlots();
  ASSERT_EQ(slots.size(), 1U);
  EXPECT_LT((slots[0].pose.translation() - Eigen::Vector3d(2 * s, 1.5 * s, 0.5 * s)).norm(), 1e-12);
  EXPECT_LT((slots[0].size - world.boxes[0].size).norm(), 1e-12);
  EXPECT_EQ(task->PlacedBoxes(world), std::vector<bool>{false});
  // Reaching, the task senses the block straight ahead.
  const std::array<double, 2> ahead = task->Sense(layout, world, 0);
  EXPECT_NEAR(ahead[0], 1, 1e-12);
  EXPECT_NEAR(ahead[1], 0, 1e-12);
  EXPECT_EQ(task->Stage(), "stage 1 of 4, REACH_BLOCK: 0% (block 1 to slot 1)");
  // Through to BRING_BLOCK: it then senses the way from the block to its
  // slot, side_modules (2) to the block's right: a unit bearing while
  // more than a module away, shorter within it, zeros on the slot.
  world.pose.translation().y() = 0.5 * s;  // touching the block
  task->Observe(layout, world);
  world.Latch(0);
  task->Observe(layout, world);
  const auto sense_with_block_at = [&](double x_modules) {
    world.boxes[0].pose.translation().x() = x_modules * s;
    return task->Sense(layout, world, 0);
  };
  for (const auto& [x, right] : std::vector<std::pair<double, double>>{
           {0.0, 1.0}, {1.0, 1.0}, {1.5, 0.5}, {1.9, 0.1}, {2.0, 0.0}, {2.5, -0.5}}) {
    const std::array<double, 2> way = sense_with_block_at(x);
    EXPECT_NEAR(way[0], 0, 1e-12) << "the block at x = " << x;
    EXPECT_NEAR(way[1], -right, 1e-12) << "the block at x = " << x;  // to the module's right
  }
}

// ArrivalSense over random headings and ways: BearingSense's bearing of the
// same way from the module's centre, with the length min(1, way / fade).
TEST(Build, TheWayToTheSlotIsItsBearingFadingWithinAModule) {
  const SimConfig config = BuildConfig();
  const double s = config.module_size_m;
  const CreatureLayout layout = BuildLayout(Single(), config, 0.0);
  ScriptedWorld world;
  Rng rng(34);
  const auto uniform = [&](double low, double high) {
    return low + (high - low) * rng.UniformReal();
  };
  for (int i = 0; i < 200; ++i) {
    world.pose = Eigen::Isometry3d::Identity();
    world.pose.linear() = Yaw(uniform(-180, 180));
    world.pose.translation() = Eigen::Vector3d(uniform(-1, 1), uniform(-1, 1), 0.5 * s);
    const Eigen::Vector3d from(uniform(-4, 4) * s, uniform(-4, 4) * s, 0.5 * s);
    const Eigen::Vector3d way(uniform(-3, 3) * s, uniform(-3, 3) * s,
                              uniform(0, 1) * s);  // height is ignored
    const std::array<double, 2> sense = ArrivalSense(layout, world, 0, from, from + way, s);
    const Eigen::Vector3d centre = world.pose * layout.joints[0].anchor;
    const std::array<double, 2> bearing = BearingSense(layout, world, 0, centre + way);
    const double length = std::min(1.0, std::hypot(way.x(), way.y()) / s);
    EXPECT_NEAR(std::hypot(sense[0], sense[1]), length, 1e-12) << "case " << i;
    EXPECT_NEAR(sense[0], bearing[0] * length, 1e-12) << "case " << i;
    EXPECT_NEAR(sense[1], bearing[1] * length, 1e-12) << "case " << i;
  }
}

TEST(Build, ABlockSetOnItsSlotIsPlacedAndOneTurnedBeyondTheToleranceIsNot) {
  const SimConfig config = BuildConfig();
  const double s = config.module_size_m;
  const CreatureLayout layout = BuildLayout(Single(), config, 0.0);
  const Eigen::Vector3d slot(2 * s, 1.5 * s, 0.5 * s);
  enum class Way { kCarried, kHeldAtEnd, kLetGoAtItsStart, kNeverLatched };
  struct Case {
    std::string what;
    Eigen::Vector3d offset;  // from the slot
    double yaw_deg;
    Way way;
    double placed;
  };
  const double tolerance = BuildSpec{}.place_tolerance_deg;  // 15
  const std::vector<Case> cases = {
      {"on its slot", {0, 0, 0}, 0, Way::kCarried, 1},
      {"a quarter turn: the same cube", {0, 0, 0}, 90, Way::kCarried, 1},
      {"within the turn", {0, 0, 0}, tolerance - 1, Way::kCarried, 1},
      {"turned beyond the tolerance", {0, 0, 0}, tolerance + 1, Way::kCarried, 0},
      {"within the distance", {0.2 * s, 0.1 * s, 0}, 0, Way::kCarried, 1},
      {"beyond the distance", {0.3 * s, 0, 0}, 0, Way::kCarried, 0},
      {"pushed there, never latched", {0, 0, 0}, 0, Way::kNeverLatched, 0},
      {"latched, let go where it stood, pushed there", {0, 0, 0}, 0, Way::kLetGoAtItsStart, 0},
      {"still welded at the end", {0, 0, 0}, 0, Way::kHeldAtEnd, 0},
  };
  for (const Case& c : cases) {
    ScriptedWorld world;
    std::unique_ptr<Task> task = MakeTask(config, 0);
    task->Begin(layout, world);
    if (c.way != Way::kNeverLatched) {
      world.Latch(0);
      task->Observe(layout, world);
    }
    if (c.way == Way::kLetGoAtItsStart) {
      world.Release();
      task->Observe(layout, world);
    }
    world.boxes[0].pose.linear() = Yaw(c.yaw_deg);
    world.boxes[0].pose.translation() = slot + c.offset;
    if (c.way == Way::kCarried)
      world.Release();  // let go where it was brought
    task->Observe(layout, world);
    const TaskScore score = task->Score(layout, world);
    EXPECT_EQ(MetricOf(score.metrics, "blocks_placed"), c.placed) << c.what;
    EXPECT_EQ(task->PlacedBoxes(world), std::vector<bool>{c.placed == 1}) << c.what;
    EXPECT_EQ(MetricOf(score.metrics, "blocks_held_at_end"), c.way == Way::kHeldAtEnd ? 1 : 0)
        << c.what;
    EXPECT_EQ(MetricOf(score.metrics, "welds_formed"), c.way == Way::kNeverLatched ? 0 : 1)
        << c.what;
    EXPECT_NEAR(MetricOf(score.metrics, "mean_slot_distance_modules"), c.offset.norm() / s, 1e-12)
        << c.what;
  }
}

TEST(Build, TheStagesAdvanceInOrderOnePerStepAndTheFitnessRunsThroughThem) {
  SimConfig config = BuildConfig();
  config.motion_s = 10 * config.time_step_s;  // a motion of 10 steps
  ASSERT_EQ(config.MotionSteps(), 10);
  const double s = config.module_size_m;
  const CreatureLayout layout = BuildLayout(Single(), config, 0.0);
  ScriptedWorld world;
  std::unique_ptr<Task> task = MakeTask(config, 0);
  task->Begin(layout, world);
  struct Step {
    std::function<void()> act;
    double stages_completed, fitness;
  };
  const Eigen::Vector3d slot(2 * s, 1.5 * s, 0.5 * s);
  // Default stages: REACH (ends 0.1 from the block, which starts 0.5
  // away), LATCH, BRING (ends 0.25 from the slot, 2 away), RELEASE (open:
  // half whether the block lies placed, half the share of the 4 steps
  // after the one it began in that it did).
  const std::vector<Step> steps = {
      {[&] {
         world.pose.translation().y() = 0.2 * s;
       },
       0, 0.5},  // 0.3 left of 0.4
      {[&] {
         world.pose.translation().y() = 0.45 * s;
       },
       1, 1},  // within 0.1: latch next
      {[] {}, 1, 1},
      {[&] {
         world.Latch(0);
       },
       2, 2},
      {[&] {
         world.boxes[0].pose.translation().x() += 1 * s;
       },
       2, 2 + 1 / 1.75},
      {[&] {
         world.boxes[0].pose.translation() = slot;
       },
       3, 3},  // held: not placed yet
      {[&] {
         world.Release();
       },
       3, 3 + (1 + 1 / 4.0) / 2},  // let go on its slot
      {[&] {
         world.Latch(0);
       },
       3, 3 + (0 + 1 / 4.0) / 2},  // taken back
      {[&] {
         world.Release();
       },
       3, 3 + (1 + 2 / 4.0) / 2},  // let go again
      {[] {}, 3, 3 + (1 + 3 / 4.0) / 2},
  };
  for (size_t i = 0; i < steps.size(); ++i) {
    steps[i].act();
    ASSERT_EQ(task->Observe(layout, world), "");
    const TaskScore score = task->Score(layout, world);
    EXPECT_EQ(MetricOf(score.metrics, "stages_completed"), steps[i].stages_completed)
        << "step " << i;
    EXPECT_NEAR(score.fitness, steps[i].fitness, 1e-12) << "step " << i;
  }

  // Every condition holding at once from the first step: still one stage
  // per step, none skipped.
  ScriptedWorld at_once;
  task = MakeTask(config, 0);
  task->Begin(layout, at_once);
  at_once.pose.translation().y() = 0.5 * s;  // touching the block
  at_once.Latch(0);
  for (const double completed : {1, 2, 2}) {
    task->Observe(layout, at_once);
    EXPECT_EQ(MetricOf(task->Score(layout, at_once).metrics, "stages_completed"), completed);
  }
  at_once.boxes[0].pose.translation() = slot;
  at_once.Release();
  for (const double completed : {3, 3}) {
    task->Observe(layout, at_once);
    EXPECT_EQ(MetricOf(task->Score(layout, at_once).metrics, "stages_completed"), completed);
  }
  // Placed from the step the last stage began in (the 4th of 10).
  EXPECT_NEAR(task->Score(layout, at_once).fitness, 3 + (1 + 1 / 6.0) / 2, 1e-12);
}

TEST(Build, EachBlockGoesToTheSlotOfTheLeastSummedDistanceNearestFirst) {
  // Two blocks and two slots where the nearest block's nearest slot is the
  // wrong one: block 0 at x = 0 and block 1 at x = 3, slots at x = 2 and
  // x = 5. Greedy would give block 1 the slot at 2 (1 away) and block 0
  // the one at 5 (5 away): 6 in all; the least sum is 2 + 2 = 4.
  BuildSpec spec;
  spec.blocks = {{0, 1, 0, 0}, {3, 1, 0, 0}};
  spec.slots = {{2, 1, 0, 0}, {5, 1, 0, 0}};
  const SimConfig config = BuildConfig(spec);
  ASSERT_EQ(SimConfigError(config), "");
  const double s = config.module_size_m;
  const CreatureLayout layout = BuildLayout(Single(), config, 0.0);
  ScriptedWorld world;
  std::unique_ptr<Task> task = MakeTask(config, 0);
  task->Begin(layout, world);
  // Block 0 is nearest the creature: first, to the slot at x = 2.
  EXPECT_EQ(task->Stage(), "stage 1 of 8, REACH_BLOCK: 0% (block 1 to slot 1)");
  const TaskScore score = task->Score(layout, world);
  EXPECT_NEAR(MetricOf(score.metrics, "mean_slot_distance_modules"), 2.0, 1e-12);
  (void)s;
}

TEST(Build, AStackIsBuiltFromTheGroundUp) {
  // Two blocks, two slots stacked at x = 3: the least-sum matching gives
  // the ground slot to the block nearer it (x = 1.5) and the upper slot to
  // the one nearer the creature (x = 0). Yet the first to fetch is the
  // ground slot's: the upper one has nothing to stand on yet.
  BuildSpec spec;
  spec.blocks = {{0, 1, 0, 0}, {1.5, 1, 0, 0}};
  spec.slots = {{3, 1, 1, 0}, {3, 1, 0, 0}};  // the upper one listed first
  const SimConfig config = BuildConfig(spec);
  ASSERT_EQ(SimConfigError(config), "");
  const CreatureLayout layout = BuildLayout(Single(), config, 0.0);
  ScriptedWorld world;
  std::unique_ptr<Task> task = MakeTask(config, 0);
  task->Begin(layout, world);
  EXPECT_EQ(task->Stage(), "stage 1 of 8, REACH_BLOCK: 0% (block 2 to slot 2)");
}

TEST(Build, ACubeTurnedByAnyOfItsSymmetriesFillsTheSameSlot) {
  Rng rng(33);
  const auto random_turn = [&] {
    const Eigen::Quaterniond q(rng.UniformReal() - 0.5, rng.UniformReal() - 0.5,
                               rng.UniformReal() - 0.5, rng.UniformReal() - 0.5);
    return q.normalized().toRotationMatrix();
  };
  double largest = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d a = random_turn(), b = random_turn();
    // Symmetric, and a quarter turn about any face axis is no turn.
    EXPECT_NEAR(CubeTurn(a, b), CubeTurn(b, a), 1e-9);
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Matrix3d quarter =
          Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
      EXPECT_NEAR(CubeTurn(a, a * quarter), 0, 1e-6);
    }
    // A turn below 45 degrees about a face axis is that turn.
    const double angle = rng.UniformReal() * kPi / 4;
    const Eigen::Matrix3d turned =
        a * Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(i % 3)).toRotationMatrix();
    EXPECT_NEAR(CubeTurn(a, turned), angle, 1e-6);
    largest = std::max(largest, CubeTurn(a, b));
  }
  // No two orientations of a cube are farther apart than 62.8 degrees: the
  // largest misorientation under cubic symmetry (Mackenzie 1958).
  EXPECT_LE(largest * 180 / kPi, 62.81);
}

TEST(Build, BadSettingsAreRefusedByTheirField) {
  struct Case {
    std::function<void(BuildSpec&)> set;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](BuildSpec& b) {
         b.blocks = {{0, 1, 0, 0}, {0.5, 1.2, 0, 30}};
         b.slots = {{3, 1, 0, 0}};
       },
       "task.build.blocks[1] overlaps blocks[0]"},
      {[](BuildSpec& b) {
         b.blocks = {{0, 1, 0, 0}, {2, 1, 0, 0}};
         b.slots = {{3, 1, 0, 0}, {3.9, 1.2, 0, 0}};
       },
       "task.build.slots[1] overlaps slots[0]"},
      {[](BuildSpec& b) {
         b.blocks = {{0, 1, -0.5, 0}};
         b.slots = {{3, 1, 0, 0}};
       },
       "task.build.blocks[0].z_modules = -0.5 is below the ground"},
      {[](BuildSpec& b) {
         b.blocks = {{0, 0.6, 0, 45}};
         b.slots = {{3, 1, 0, 0}};
       },
       "task.build.blocks[0] reaches y = -0.107, behind the creature's front"},
      {[](BuildSpec& b) {
         b.blocks = {{0, 1, 0, 0}};
       },
       "task.build lists 1 blocks and 0 slots"},
      {[](BuildSpec& b) {
         b.blocks = {{0, 1, 0, 0}};
         b.slots = {{3, 1, 0, 0}, {5, 1, 0, 0}};
       },
       "task.build.slots has 2 slots but blocks only 1"},
      {[](BuildSpec& b) {
         b.stages = {{"FLY", 1, 1}};
       },
       "task.build.stages[0].kind = \"FLY\" is not a stage of BUILD"},
      {[](BuildSpec& b) {
         b.stages = {{kReleaseBlock, 1, 1}, {kReleaseBlock, 1, 1}};
       },
       "task.build.stages has 2 RELEASE_BLOCK stages, but the scene has 1 slots"},
      {[](BuildSpec& b) {
         b.count = 8;  // touching neighbours, each shifted: some overlap
         b.distance_modules = 3;
         b.spacing_modules = 1;
         b.scatter_modules = 1;
       },
       "the generator's (task.build.count, distance_modules, spacing_modules, scatter_modules, "
       "seed = 1) blocks["},
      {[](BuildSpec& b) {
         b.place_tolerance_modules = 0.6;
       },
       "task.build.place_tolerance_modules = 0.6 is outside (0, 0.5]"},
      {[](BuildSpec& b) {
         b.count = 9;
       },
       "task.build.count = 9 is outside [1, 8]"},
  };
  for (const Case& c : cases) {
    BuildSpec spec;
    c.set(spec);
    const std::string error = SimConfigError(BuildConfig(spec));
    EXPECT_NE(error.find(c.expected), std::string::npos) << error << "\nexpected: " << c.expected;
  }
  // Touching faces are no overlap: a given row and a stack are accepted,
  // and so are turned blocks that come close without meeting.
  BuildSpec fine;
  fine.blocks = {{0, 1, 0, 0}, {1, 1, 0, 0}, {3, 1, 0, 45}, {4.5, 1, 0, 45}};
  fine.slots = {{-3, 4, 0, 0}, {-3, 4, 1, 0}, {-3, 5, 0, 90}};
  EXPECT_EQ(SimConfigError(BuildConfig(fine)), "");
  // docs/reconfiguration.md's copy of a small tree of cubes (a T) is given
  // slots; so is a slot on the walking axis, straight ahead of its block.
  BuildSpec tree;
  tree.blocks = {{-3, 1, 0, 0}, {-1, 1, 0, 0}, {1, 1, 0, 0}, {3, 1, 0, 0}};
  tree.slots = {{6, 1, 0, 0}, {6, 2, 0, 0}, {6, 3, 0, 0}, {7, 2, 0, 0}};
  EXPECT_EQ(SimConfigError(BuildConfig(tree)), "");
  BuildSpec ahead;
  ahead.blocks = {{0, 1, 0, 0}};
  ahead.slots = {{0, 3, 0, 0}};
  EXPECT_EQ(SimConfigError(BuildConfig(ahead)), "");
  BuildSpec on_slot;
  on_slot.blocks = {{0, 1, 0, 0}};
  on_slot.slots = {{0.5, 1.2, 0, 0}};
  EXPECT_NE(SimConfigError(BuildConfig(on_slot)).find("task.build.blocks[0] starts on slots[0]"),
            std::string::npos);
  // Without connectors a block cannot be latched.
  SimConfig config = BuildConfig();
  config.connectors.enabled = false;
  EXPECT_NE(SimConfigError(config).find("connectors"), std::string::npos);
  EXPECT_EQ(SimConfigError(BuildConfig()), "");
}

TEST(Build, TheGeneratorPutsARowOrAStackBesideTheBlocks) {
  BuildSpec spec;
  spec.count = 3;
  BuildScene row = MakeBuildScene(spec);
  ASSERT_EQ(row.blocks.size(), 3U);
  ASSERT_EQ(row.slots.size(), 3U);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(row.blocks[k], (BlockPose{2.0 * k - 2, 1, 0, 0}));
    EXPECT_EQ(row.slots[k], (BlockPose{4, 1.0 + k, 0, 0}));  // side_modules beyond x = 2
  }
  spec.layout = StructureLayout::kStack;
  const BuildScene stack = MakeBuildScene(spec);
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(stack.slots[k], (BlockPose{4, 1, 1.0 * k, 0}));
  EXPECT_EQ(BuildStages(spec).size(), 12U);
  // Scattered, each draw the same for the same seed, and another for another.
  spec.scatter_modules = 0.3;
  EXPECT_EQ(MakeBuildScene(spec).blocks, MakeBuildScene(spec).blocks);
  BuildSpec other = spec;
  other.seed = 2;
  EXPECT_NE(MakeBuildScene(spec).blocks, MakeBuildScene(other).blocks);
}

// --- In the real world ---------------------------------------------------

// A still chain of molecubes along their front faces (y), latching from
// the first latch step for the whole window.
Genome StillLatchingChain(int modules) {
  Gene still = SineGene({{0, 0, 0}, {0, 0, 0}});
  still.push_back(0);
  still.push_back(kLatchWindowSteps - 1);
  Genome chain;
  for (int i = 0; i < modules; ++i)
    chain.modules.push_back(Module{ModuleType::kMolecube, 0,
                                   static_cast<uint8_t>(i + 1 < modules ? 1 << kFront : 0), still});
  return chain;
}

TEST(Build, AStillChainLatchesTheBlockAtItsNoseAndHoldsItSoPlacesNothing) {
  BuildSpec spec;
  spec.distance_modules = 0.55;  // the block's near face 0.05 modules from the nose
  SimConfig config = BuildConfig(spec);
  config.motion_s = 4;
  const EvaluationResult r = Evaluate(StillLatchingChain(3), config);
  ASSERT_EQ(r.status, EvalStatus::kOk) << r.reason;
  ASSERT_GE(r.welds.size(), 1U);
  EXPECT_EQ(r.welds[0].cause, WeldRecord::Cause::kCapture);
  EXPECT_EQ(r.welds[0].other.block, 0);
  const auto metric = [&](const char* name) {
    return *r.FindMetric(name);
  };
  EXPECT_EQ(metric("welds_formed"), 1);
  EXPECT_EQ(metric("blocks_held_at_end"), 1);
  EXPECT_EQ(metric("blocks_placed"), 0);
  // Reached and latched; it brings the block nowhere.
  EXPECT_EQ(metric("stages_completed"), 2);
  EXPECT_NEAR(r.fitness, 2, 0.02);
  EXPECT_NEAR(metric("mean_slot_distance_modules"), 2, 0.02);
}

TEST(Build, RandomCreaturesScoreTheirStagesRepeatablyBitForBit) {
  SimConfig config = BuildConfig();
  config.motion_s = 6;
  RandomCreatureOptions options;
  options.limits = config.Limits();
  Rng rng(61);
  for (int i = 0; i < 12; ++i) {
    const Genome genome = RandomCreature(3 + i % 7, options, rng);
    const EvaluationResult a = Evaluate(genome, config), b = Evaluate(genome, config);
    ASSERT_EQ(a.status, EvalStatus::kOk) << a.reason;
    EXPECT_TRUE(a.SameOutcome(b)) << "creature " << i;
    const double completed = *a.FindMetric("stages_completed");
    // Each default stage weighs 1; a closed stage's progress is below 1.
    EXPECT_GE(a.fitness, completed - 1e-12);
    EXPECT_LE(a.fitness, completed + 1 + 1e-12);
    EXPECT_LE(*a.FindMetric("blocks_placed"), 1);
    EXPECT_LE(*a.FindMetric("blocks_held_at_end"), *a.FindMetric("welds_formed"));
  }
}

}  // namespace
}  // namespace molecube::sim
