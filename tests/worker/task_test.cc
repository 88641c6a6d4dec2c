// The task seam and its tasks: each task's score on a hand-made case with a
// known answer (a scripted world behind the CreatureWorld seam), the
// tasks' scenes in the real world (a box that slides as Coulomb says, holds
// below its friction angle and rests on a creature; terrain that holds a
// creature up), the terrain's heights at known points, bad settings
// refused by name, and locomotion's metrics as they always were.
#include "worker/sim/task.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include "common/config.h"
#include "common/directive.h"
#include "common/genome_file.h"
#include "common/proto_codec.h"
#include "common/random_creature.h"
#include "common/representations/articulated_spec.h"
#include "common/representations/rigid_groups_spec.h"
#include "common/rng.h"
#include "common/tasks/assemble_spec.h"
#include "common/tasks/push_spec.h"
#include "common/tasks/target_spec.h"
#include "common/trials.h"
#include "tests/worker/kind_files.h"
#include "tests/worker/scripted_world.h"
#include "worker/sim/controller.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/simulator.h"
#include "worker/sim/tasks/locomotion_task.h"
#include "worker/sim/tasks/push_task.h"
#include "worker/sim/tasks/target_task.h"
#include "worker/sim/tasks/terrain_task.h"
#include "worker/sim/terrain.h"

namespace molecube::sim {
namespace {

constexpr double kPi = std::numbers::pi;

Genome Example(const std::string& name) {
  return LoadGenomeFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/" + name + ".pbtxt", 30);
}

double MetricOf(const std::vector<Metric>& metrics, const std::string& name) {
  for (const Metric& m : metrics)
    if (m.name == name)
      return m.value;
  ADD_FAILURE() << "no metric " << name;
  return NAN;
}

// The metric of this name in a result (0 and a failure if it has none).
double MetricOf(const EvaluationResult& result, const std::string& name) {
  const double* value = result.FindMetric(name);
  EXPECT_NE(value, nullptr) << "no metric " << name;
  return value != nullptr ? *value : 0;
}

SimConfig WithTask(const std::string& name) {
  SimConfig config;
  config.task = TaskOfName(name);
  return config;
}

// --- LOCOMOTION ----------------------------------------------------------

TEST(LocomotionTask, ItsMetricsAreTheDisplacementAndItsFitnessPaperEq2OnRandomCreatures) {
  const SimConfig config;
  RandomCreatureOptions options;
  Rng rng(71);
  for (int i = 0; i < 24; ++i) {
    const Genome genome = RandomCreature(2 + i % 7, options, rng);
    const EvaluationResult r = Evaluate(genome, config);
    ASSERT_EQ(r.status, EvalStatus::kOk) << r.reason;
    ASSERT_EQ(r.metrics.size(), 2u);
    EXPECT_EQ(r.metrics[0].name, "dx_modules");
    EXPECT_EQ(r.metrics[1].name, "dy_modules");
    const double dx = r.metrics[0].value, dy = r.metrics[1].value;
    EXPECT_EQ(r.fitness, dy - config.lateral_weight * std::abs(dx)) << "creature " << i;
  }
}

TEST(LocomotionTask, ALocomotionConfigWritesNoTaskSoItsBytesAreAsBefore) {
  EXPECT_FALSE(SimConfigToProto(SimConfig{}).has_task());
  EXPECT_TRUE(SimConfigToProto(WithTask("PUSH")).has_task());
}

// --- PUSH ----------------------------------------------------------------

TEST(PushTask, TheBoxGoesAheadOfTheCreatureAndScoresItsDisplacement) {
  SimConfig config = WithTask("PUSH");
  const double s = config.module_size_m;
  const Genome genome = Example("single");  // one molecube: a cube at the origin
  const CreatureLayout layout = BuildLayout(genome, config, 0.0);
  ScriptedWorld world;
  std::unique_ptr<Task> task = MakeTask(config, 0);
  task->Begin(layout, world);
  ASSERT_EQ(world.BoxCount(), 1);
  // The cube reaches y = s/2; the box's near face is gap_modules beyond.
  const BoxBody box = world.boxes[0];  // as placed
  EXPECT_NEAR(box.pose.translation().x(), 0.0, 1e-12);
  EXPECT_NEAR(box.pose.translation().y(), 0.5 * s + 0.5 * s + 0.5 * s, 1e-12);
  EXPECT_NEAR(box.pose.translation().z(), 0.5 * s, 1e-12);
  EXPECT_NEAR(box.size.x(), 2 * s, 1e-12);
  EXPECT_EQ(box.mass_kg, config.task.Get<PushSpec>().box_mass_kg);
  EXPECT_EQ(box.friction, config.task.Get<PushSpec>().box_friction);
  // Pushed 2 modules ahead and 0.3 sideways: 2 - 0.5 * 0.3.
  world.boxes[0].pose.translation() += Eigen::Vector3d(-0.3 * s, 2.0 * s, 0);
  world.pose.translation() += Eigen::Vector3d(0, 1.5 * s, 0);
  const TaskScore score = task->Score(layout, world);
  EXPECT_NEAR(score.fitness, 1.85, 1e-12);
  EXPECT_NEAR(MetricOf(score.metrics, "box_dy_modules"), 2.0, 1e-12);
  EXPECT_NEAR(MetricOf(score.metrics, "box_dx_modules"), -0.3, 1e-12);
  EXPECT_NEAR(MetricOf(score.metrics, "dy_modules"), 1.5, 1e-12);
  ASSERT_TRUE(task->Marker().has_value());
  EXPECT_NEAR((*task->Marker() - box.pose.translation()).norm(), 0.0, 1e-12);
}

TEST(PushTask, TheSampleWalkerPushesAWallWideBoxAheadOfIt) {
  // The walker's directives script it along +y; a box too wide to walk round
  // must go ahead of it, and score what it went.
  SimConfig config = WithTask("PUSH");
  config.task.Get<PushSpec>().box_width_modules = 20;
  config.task.Get<PushSpec>().box_mass_kg = 0.2;
  const EvaluationResult r = Evaluate(Example("walker"), config);
  ASSERT_EQ(r.status, EvalStatus::kOk) << r.reason;
  const double box_dy = *r.FindMetric("box_dy_modules");
  EXPECT_GT(box_dy, 2.0);
  EXPECT_EQ(r.fitness, box_dy - config.lateral_weight * std::abs(*r.FindMetric("box_dx_modules")));
  // The creature cannot have passed through it. Behind the box's near face
  // (half a module ahead of the chain's front at the start, plus what the
  // box went), a chain turned across the box has its centre of mass at most
  // box_dy + 2 ahead (its front half of 2 modules and the gap, less the half
  // module of its thickness); the box yaws a little where the chain pushes
  // it off centre. Through the box, it would be a module deeper still.
  EXPECT_LT(*r.FindMetric("dy_modules"), box_dy + 2.5);
}

// A box alone on ground tilted by `tilt_deg` (downhill along +y): how far
// it moved in `seconds` after it was placed at rest.
double BoxSlide(double tilt_deg, double box_friction, double seconds) {
  SimConfig config;
  config.ground_tilt_deg = tilt_deg;
  const double s = config.module_size_m;
  PreparedCreature creature = Prepare(Example("passive_block"), config);
  BoxBody box;
  box.size = Eigen::Vector3d(s, s, s);
  box.mass_kg = 0.5;
  box.friction = box_friction;
  box.pose.translation() = Eigen::Vector3d(0, 10 * s, s / 2);
  const int b = creature.world->AddBox(box);
  const Eigen::Vector3d start = creature.world->Box(b).com;
  const int steps = static_cast<int>(std::lround(seconds / config.time_step_s));
  for (int i = 0; i < steps; ++i)
    creature.world->Step();
  const Eigen::Vector3d moved = creature.world->Box(b).com - start;
  return std::hypot(moved.x(), moved.y());
}

TEST(PushTask, TheBoxSlidesDownASlopeAsCoulombSaysWithItsOwnFriction) {
  const double g = SimConfig{}.gravity_m_s2;
  const double mu = 0.2, tilt = 20.0 * kPi / 180;
  const double a = g * (std::sin(tilt) - mu * std::cos(tilt));  // 1.51 m/s^2
  // d = a t^2 / 2 from rest: the acceleration from two times.
  const double d1 = BoxSlide(20.0, mu, 1.0), d2 = BoxSlide(20.0, mu, 2.0);
  EXPECT_NEAR(2 * d1, a, 0.03 * a);
  EXPECT_NEAR(2 * d2 / 4, a, 0.03 * a);
}

TEST(PushTask, TheBoxHoldsOnASlopeBelowItsFrictionAngle) {
  // 20 degrees, below atan(0.8) = 38.7: static friction holds it.
  EXPECT_LT(BoxSlide(20.0, 0.8, 3.0), 0.001);
}

TEST(PushTask, ABoxOnTheCreatureRestsOnItInsteadOfFallingThrough) {
  SimConfig config;
  const double s = config.module_size_m;
  PreparedCreature creature = Prepare(Example("passive_block"), config);  // 2 x 2 x 2 modules
  double top = 0;
  for (const Part& p : creature.layout.parts)
    top = std::max(top, p.module_centre.z() + s / 2);
  BoxBody box;
  box.size = Eigen::Vector3d(s, s, s);
  box.mass_kg = 0.5;
  box.pose.translation() =
      Eigen::Vector3d(creature.layout.parts[0].module_centre.x(),
                      creature.layout.parts[0].module_centre.y(), top + s / 2 + 0.01 * s);
  const int b = creature.world->AddBox(box);
  for (int i = 0; i < 120; ++i)
    creature.world->Step();
  const Eigen::Vector3d com = CentreOfMass(creature.layout, *creature.world);
  const double creature_top = com.z() + s;  // the block's centre is a module below its top
  EXPECT_NEAR(creature.world->Box(b).com.z(), creature_top + s / 2, 0.02 * s);
}

// --- TARGET --------------------------------------------------------------

// --- Tasks made of stages (docs/tasks.md, "Stages") ------------------------

// The task's config with these stages in its settings.
template <class Spec>
SimConfig WithStages(const std::string& task, std::vector<StageSpec> stages) {
  SimConfig config = WithTask(task);
  Spec spec = config.task.Get<Spec>();
  spec.stages = std::move(stages);
  config.task = TaskChoice::Of(spec);
  EXPECT_EQ(SimConfigError(config), "");
  return config;
}

TEST(Stages, PushAndTargetAsOneStageTasksGiveTheirFitnessToTheBit) {
  const SimConfig push = WithTask("PUSH"), target = WithTask("TARGET");
  const SimConfig push_staged = WithStages<PushSpec>("PUSH", {{kPushBox, 1.0, 1.0}});
  const SimConfig target_staged = WithStages<TargetSpec>("TARGET", {{kReachTarget, 1.0, 1.0}});
  RandomCreatureOptions options;
  options.limits = push.Limits();
  Rng rng(24);
  for (int i = 0; i < 24; ++i) {
    const Genome genome = RandomCreature(3 + i % 8, options, rng);
    for (const auto& [plain, staged] :
         {std::pair{&push, &push_staged}, {&target, &target_staged}}) {
      const EvaluationResult a = Evaluate(genome, *plain), b = Evaluate(genome, *staged);
      ASSERT_EQ(a.status, EvalStatus::kOk) << a.reason;
      EXPECT_EQ(std::bit_cast<uint64_t>(a.fitness), std::bit_cast<uint64_t>(b.fitness))
          << plain->task.kind() << ", creature " << i << ": " << a.fitness << " vs " << b.fitness;
      EXPECT_EQ(MetricOf(b, "stages_completed"), 0);
      EXPECT_EQ(MetricOf(b, "stage_progress"), a.fitness);
    }
  }
}

TEST(Stages, ReachTheBoxThenPushItScoresTheStagesItReached) {
  // Reach the box (a part within 0.1 module of its footprint), worth 2; then
  // push it.
  const SimConfig config =
      WithStages<PushSpec>("PUSH", {{kReachBox, 2.0, 0.1}, {kPushBox, 1.0, 1.0}});
  RandomCreatureOptions options;
  options.limits = config.Limits();
  Rng rng(25);
  int reached = 0;
  for (int i = 0; i < 16; ++i) {
    const Genome genome = RandomCreature(3 + i % 8, options, rng);
    const EvaluationResult r = Evaluate(genome, config);
    ASSERT_EQ(r.status, EvalStatus::kOk) << r.reason;
    const double completed = MetricOf(r, "stages_completed"),
                 progress = MetricOf(r, "stage_progress");
    if (completed == 0) {
      EXPECT_DOUBLE_EQ(r.fitness, 2 * progress);
    } else {
      ++reached;
      EXPECT_EQ(completed, 1);
      // The open stage: the box's eq. 2 since the creature reached it, at
      // most what PUSH alone scores, which counts from where it was placed
      // (the box does not move before it is reached, to rounding).
      EXPECT_NEAR(progress,
                  MetricOf(r, "box_dy_modules") - 0.5 * std::abs(MetricOf(r, "box_dx_modules")),
                  0.01);
      EXPECT_DOUBLE_EQ(r.fitness, 2 + progress);
    }
  }
  std::printf("[figure] %d of 16 random creatures reached the box\n", reached);
  EXPECT_GE(reached, 1);
}

TEST(Stages, EachStageStartsAtZeroSoTheFitnessIsContinuousThroughTheMotion) {
  // The running fitness after each motion step, over random creatures,
  // for stages whose later ones measure what the first did: were a later
  // stage measured from the trial's start, it would begin where the first
  // left off, and the fitness would jump by the first's whole way.
  struct Case {
    SimConfig config;
    double bound;  // the largest step-to-step change of the fitness allowed
  };
  // A light first stage, so that its own steps stay small: its weight
  // spread over its way (1 module to the target, about 0.4 to the box).
  const std::vector<Case> cases = {
      {WithStages<TargetSpec>("TARGET", {{kReachTarget, 0.1, 4.0}, {kReachTarget, 1.0, 1.0}}), 0.3},
      {WithStages<PushSpec>("PUSH", {{kReachBox, 0.1, 0.1}, {kReachBox, 1.0, 1.0}}), 0.25},
  };
  RandomCreatureOptions options;
  options.limits = cases[0].config.Limits();
  for (const Case& c : cases) {
    Rng rng(26);
    int crossed = 0;
    double largest = 0;
    for (int i = 0; i < 12; ++i) {
      const Genome genome = RandomCreature(3 + i % 8, options, rng);
      const PreparedCreature prepared = Prepare(genome, c.config);
      const int rest_steps = c.config.RestSteps();
      double previous = 0;
      const EvaluationResult r = Evaluate(
          genome, c.config, 0, [&](int step, const CreatureWorld& world, const Task& task) {
            if (step < rest_steps)
              return;
            const double now = task.ScoreSoFar(prepared.layout, world);
            if (step > rest_steps)
              largest = std::max(largest, std::abs(now - previous));
            previous = now;
          });
      ASSERT_EQ(r.status, EvalStatus::kOk) << r.reason;
      EXPECT_EQ(previous, r.fitness);
      crossed += MetricOf(r, "stages_completed") >= 1 ? 1 : 0;
    }
    std::printf("[figure] %s: %d of 12 crossed into the second stage; largest step %.4f\n",
                c.config.task.kind().c_str(), crossed, largest);
    EXPECT_GE(crossed, 1) << c.config.task.kind();
    EXPECT_LT(largest, c.bound) << c.config.task.kind();
  }
}

TEST(TargetTask, ACreatureThatEndsAtTheTargetClosedTheWholeDistance) {
  SimConfig config = WithTask("TARGET");
  config.task.Get<TargetSpec>().bearings_deg = {-60, 30, 135};
  const double s = config.module_size_m;
  const CreatureLayout layout = BuildLayout(Example("single"), config, 0.0);
  for (int trial = 0; trial < 6; ++trial) {
    ScriptedWorld world;
    world.pose.translation() = Eigen::Vector3d(0.2, -0.1, 0.05);
    std::unique_ptr<Task> task = MakeTask(config, trial);
    task->Begin(layout, world);
    const double bearing =
        config.task.Get<TargetSpec>().bearings_deg[static_cast<size_t>(trial % 3)];
    const Eigen::Vector3d target =
        world.pose.translation() +
        5 * s * Eigen::Vector3d(std::sin(bearing * kPi / 180), std::cos(bearing * kPi / 180), 0);
    ASSERT_TRUE(task->Marker().has_value());
    EXPECT_NEAR((task->Marker()->head<2>() - target.head<2>()).norm(), 0, 1e-9);
    world.pose.translation() = target;
    TaskScore score = task->Score(layout, world);
    EXPECT_NEAR(score.fitness, 5.0, 1e-9) << "trial " << trial;
    EXPECT_NEAR(MetricOf(score.metrics, "final_distance_modules"), 0, 1e-9);
    EXPECT_EQ(MetricOf(score.metrics, "bearing_deg"), bearing);
    // One module straight away from the target: 1 module lost.
    world.pose.translation() =
        Eigen::Vector3d(0.2, -0.1, 0.05) - (target - Eigen::Vector3d(0.2, -0.1, 0.05)) / 5;
    score = task->Score(layout, world);
    EXPECT_NEAR(score.fitness, -1.0, 1e-9) << "trial " << trial;
  }
}

TEST(TargetTask, EachMoleculeSensesTheTargetsBearingFromItsForwardAxis) {
  SimConfig config = WithTask("TARGET");
  const CreatureLayout layout = BuildLayout(Example("single"), config, 0.0);
  const Eigen::Vector3d anchor = layout.joints[0].anchor;
  // Forward is +y (the identity pose); the target ahead, to the right (+x)
  // and to the left.
  for (const auto& [bearing, cos, sin] :
       std::vector<std::tuple<double, double, double>>{{0, 1, 0}, {90, 0, -1}, {-90, 0, 1}}) {
    config.task.Get<TargetSpec>().bearings_deg = {bearing};
    ScriptedWorld world;
    world.pose.translation() = anchor;
    std::unique_ptr<Task> task = MakeTask(config, 0);
    task->Begin(layout, world);
    const Sensors sensors(layout, world, Eigen::Vector3d(0, 0, -1), 0.0, task.get());
    const std::array<double, 2> sensed = sensors.TaskSensors(0);
    EXPECT_NEAR(sensed[0], cos, 1e-9) << "bearing " << bearing;
    EXPECT_NEAR(sensed[1], sin, 1e-9) << "bearing " << bearing;
  }
  // Locomotion has no task sensors.
  ScriptedWorld world;
  std::unique_ptr<Task> task = MakeTask(SimConfig{}, 0);
  task->Begin(layout, world);
  const Sensors sensors(layout, world, Eigen::Vector3d(0, 0, -1), 0.0, task.get());
  EXPECT_EQ(sensors.TaskSensors(0), (std::array<double, 2>{0, 0}));
}

// --- TERRAIN -------------------------------------------------------------

TEST(Terrain, RoughGroundIsSmoothWithinItsRoughnessAndZeroBeyond) {
  TerrainSpec spec;
  spec.roughness_modules = 0.25;
  spec.cell_modules = 1;
  spec.extent_modules = 5;
  const double s = 0.1, cell = spec.cell_modules * s;
  const RoughTerrain terrain(spec, s);
  EXPECT_GT(terrain.MaxHeight(), 0);
  EXPECT_LE(terrain.MaxHeight(), 0.25 * s);
  // The border nodes (5 cells out) are 0, and a node's share reaches a
  // cell and a half from it: from 5.5 cells out the ground is flat at 0.
  for (double x : {-0.55, 0.55, 0.7, 3.0, -40.0})
    for (double y : {-0.55, 0.55, 0.0, 2.0})
      if (std::abs(x) >= 0.55 - 1e-12 || std::abs(y) >= 0.55 - 1e-12) {
        EXPECT_EQ(terrain.Height(x, y), 0.0) << x << ", " << y;
      }
  Rng rng(3);
  for (int i = 0; i < 500; ++i) {
    const double px = (rng.UniformReal() - 0.5) * 10 * cell;
    const double py = (rng.UniformReal() - 0.5) * 10 * cell;
    const double h = terrain.Height(px, py);
    EXPECT_GE(h, 0);
    EXPECT_LE(h, terrain.MaxHeight() + 1e-15);
    // The normal is the gradient's.
    const double e = 1e-7;
    const double gx = (terrain.Height(px + e, py) - terrain.Height(px - e, py)) / (2 * e);
    const double gy = (terrain.Height(px, py + e) - terrain.Height(px, py - e)) / (2 * e);
    const Eigen::Vector3d expected = Eigen::Vector3d(-gx, -gy, 1).normalized();
    EXPECT_NEAR((terrain.Normal(px, py) - expected).norm(), 0, 1e-6);
    // Height and normal are continuous across the grid's lines and the
    // spline's segment ends between them, where a piecewise surface would
    // crease (bilinear facets turned the normal by up to 28° at the lines).
    for (double offset : {0.0, 0.5}) {
      const double edge_x = (std::floor(px / cell) + offset) * cell;
      const double d = 1e-9;
      EXPECT_NEAR(terrain.Height(edge_x - d, py), terrain.Height(edge_x + d, py), 1e-9);
      const double turn = (terrain.Normal(edge_x - d, py) - terrain.Normal(edge_x + d, py)).norm();
      EXPECT_LT(turn, 1e-6) << "at x = " << edge_x << ", y = " << py;
    }
  }
  // A ground worth the name: its slopes reach several degrees.
  double steepest = 0;
  for (int i = 0; i < 500; ++i) {
    const double px = (rng.UniformReal() - 0.5) * 8 * cell;
    const double py = (rng.UniformReal() - 0.5) * 8 * cell;
    steepest = std::max(steepest, std::acos(terrain.Normal(px, py).z()));
  }
  EXPECT_GT(steepest, 5 * M_PI / 180);
  // The seed decides the ground: the same one, the same ground.
  const RoughTerrain again(spec, s);
  TerrainSpec other = spec;
  other.seed = 2;
  const RoughTerrain different(other, s);
  EXPECT_EQ(again.Height(0.1, 0.2), terrain.Height(0.1, 0.2));
  EXPECT_NE(different.Height(0.1, 0.2), terrain.Height(0.1, 0.2));
}

TEST(Terrain, TheStaircaseHasItsStepsWhereItsSettingsPutThem) {
  TerrainSpec spec;
  spec.kind = TerrainKind::kSteps;
  spec.step_height_modules = 0.25;
  spec.step_depth_modules = 2;
  spec.step_count = 3;
  const double s = 0.1, first = 0.3;
  const Staircase stairs(spec, s, first);
  const double rise = 0.025, depth = 0.2, run = Staircase::kRiserRun * s;
  EXPECT_EQ(stairs.Height(0, first - run - 1e-9), 0.0);             // before the first riser
  EXPECT_NEAR(stairs.Height(5, first - run / 2), rise / 2, 1e-12);  // half way up it
  EXPECT_NEAR(stairs.Height(-3, first + depth / 2), rise, 1e-12);   // the first tread
  EXPECT_NEAR(stairs.Height(0, first + depth + depth / 2), 2 * rise, 1e-12);
  EXPECT_NEAR(stairs.Height(0, first + 3 * depth + 10), 3 * rise, 1e-12);  // the top, for ever
  EXPECT_EQ(stairs.MaxHeight(), 3 * rise);
  EXPECT_EQ(stairs.Normal(0, first + depth / 2), Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d riser = stairs.Normal(0, first - run / 2);
  EXPECT_NEAR(riser.y() / riser.z(), -rise / run, 1e-12);  // facing the creature
}

TEST(Terrain, TheStaircaseStartsAheadOfTheCreaturesBoundingBox) {
  SimConfig config = WithTask("TERRAIN");
  config.task.Get<TerrainSpec>().kind = TerrainKind::kSteps;
  const CreatureLayout layout = BuildLayout(Example("passive_block"), config, 0.0);
  double front = -1e9;
  for (const Part& p : layout.parts)
    front = std::max(front, p.module_centre.y() + config.module_size_m / 2);
  const auto ground = MakeTerrain(config.task.Get<TerrainSpec>(), layout, config.module_size_m);
  const auto& stairs = dynamic_cast<const Staircase&>(*ground);
  EXPECT_NEAR(stairs.first_riser_y(),
              front + config.task.Get<TerrainSpec>().step_gap_modules * config.module_size_m,
              1e-12);
}

// The ground a surface at a constant height makes.
class RaisedPlane final : public GroundSurface {
 public:
  explicit RaisedPlane(double height) : height_(height) {}
  double Height(double, double) const override { return height_; }
  Eigen::Vector3d Normal(double, double) const override { return Eigen::Vector3d::UnitZ(); }
  double MaxHeight() const override { return height_; }

 private:
  double height_;
};

TEST(Terrain, ASurfaceHoldsACreatureUpAsThePlaneDoes) {
  // The same block at rest on the plane and on a surface 0.3 modules up:
  // 0.3 modules apart, to a small fraction of the contacts' tolerance.
  SimConfig config;
  const double s = config.module_size_m, raise = 0.3 * s;
  const Genome block = Example("passive_block");
  const CreatureLayout low = BuildLayout(block, config, 0.01 * s);
  const CreatureLayout high = BuildLayout(block, config, 0.01 * s + raise);
  const RaisedPlane surface(raise);
  auto on_plane = BuildRigidGroupWorld(low, config);
  auto on_surface = BuildRigidGroupWorld(high, config, &surface);
  for (int i = 0; i < 300; ++i) {
    on_plane->Step();
    on_surface->Step();
  }
  const Eigen::Vector3d a = CentreOfMass(low, *on_plane), b = CentreOfMass(high, *on_surface);
  EXPECT_NEAR(b.z() - a.z(), raise, 1e-4 * s);
  EXPECT_NEAR((b - a).head<2>().norm(), 0, 1e-4 * s);
}

TEST(Terrain, RandomCreaturesOnRoughGroundAndStairsNeverSinkThroughIt) {
  RandomCreatureOptions options;
  Rng rng(17);
  for (const TerrainKind kind : {TerrainKind::kRough, TerrainKind::kSteps}) {
    SimConfig config = WithTask("TERRAIN");
    config.task.Get<TerrainSpec>().kind = kind;
    config.task.Get<TerrainSpec>().roughness_modules = 0.5;
    config.task.Get<TerrainSpec>().step_height_modules = 0.5;
    config.motion_s = 8;
    for (int i = 0; i < 12; ++i) {
      const Genome genome = RandomCreature(3 + i % 6, options, rng);
      const PreparedCreature prepared = Prepare(genome, config);
      double deepest = 0;  // how far a part's centre went below the ground under it
      const EvaluationResult r =
          Evaluate(genome, config, 0, [&](int, const CreatureWorld& world, const Task&) {
            for (const Part& p : prepared.layout.parts) {
              const Eigen::Vector3d c = world.Group(p.group).pose * p.module_centre;
              deepest = std::max(deepest, prepared.ground->Height(c.x(), c.y()) - c.z());
            }
          });
      ASSERT_EQ(r.status, EvalStatus::kOk) << "creature " << i << ": " << r.reason;
      // A part's centre is half a module above its lowest face, on flat
      // ground; on a slope or edge its centre may dip below the height of
      // the ground under its centre, never by a whole module.
      EXPECT_LT(deepest, 0.5 * config.module_size_m) << "creature " << i;
      EXPECT_NO_FATAL_FAILURE(MetricOf(r.metrics, "dz_modules"));
    }
  }
}

TEST(TerrainTask, StepsAddTheHeightGainedToLocomotionsFitness) {
  SimConfig config = WithTask("TERRAIN");
  const Eigen::Vector3d start(0, 0, 0.05), end(0.02, 0.3, 0.1);
  config.task.Get<TerrainSpec>().kind = TerrainKind::kRough;
  EXPECT_NEAR(TerrainFitness(start, end, config), 3.0 - 0.5 * 0.2, 1e-12);
  config.task.Get<TerrainSpec>().kind = TerrainKind::kSteps;
  EXPECT_NEAR(TerrainFitness(start, end, config), 3.0 - 0.5 * 0.2 + 0.5, 1e-12);
}

// --- Settings ------------------------------------------------------------

TEST(TaskSettings, EachOutOfRangeSettingIsRefusedByItsFieldName) {
  const std::vector<std::pair<std::string, std::function<void(SimConfig&)>>> cases = {
      {"task.push.box_width_modules",
       [](SimConfig& c) {
         c.task.Get<PushSpec>().box_width_modules = 0;
       }},
      {"task.push.box_depth_modules",
       [](SimConfig& c) {
         c.task.Get<PushSpec>().box_depth_modules = -1;
       }},
      {"task.push.box_height_modules",
       [](SimConfig& c) {
         c.task.Get<PushSpec>().box_height_modules = 21;
       }},
      {"task.push.box_mass_kg",
       [](SimConfig& c) {
         c.task.Get<PushSpec>().box_mass_kg = -1;
       }},
      {"task.push.box_friction",
       [](SimConfig& c) {
         c.task.Get<PushSpec>().box_friction = NAN;
       }},
      {"task.push.gap_modules",
       [](SimConfig& c) {
         c.task.Get<PushSpec>().gap_modules = -0.1;
       }},
      {"task.target.distance_modules",
       [](SimConfig& c) {
         c.task.Get<TargetSpec>().distance_modules = 0;
       }},
      {"task.target.bearings_deg[1]",
       [](SimConfig& c) {
         c.task.Get<TargetSpec>().bearings_deg = {0, 181};
       }},
      {"task.target.bearings_deg has 17",
       [](SimConfig& c) {
         c.task.Get<TargetSpec>().bearings_deg.assign(17, 0.0);
       }},
      {"task.terrain.roughness_modules",
       [](SimConfig& c) {
         c.task.Get<TerrainSpec>().roughness_modules = 6;
       }},
      {"task.terrain.cell_modules",
       [](SimConfig& c) {
         c.task.Get<TerrainSpec>().cell_modules = 0.1;
       }},
      {"task.terrain.extent_modules",
       [](SimConfig& c) {
         c.task.Get<TerrainSpec>().extent_modules = 0;
       }},
      {"task.terrain.step_height_modules",
       [](SimConfig& c) {
         c.task.Get<TerrainSpec>().step_height_modules = -1;
       }},
      {"task.terrain.step_depth_modules",
       [](SimConfig& c) {
         c.task.Get<TerrainSpec>().step_depth_modules = 0.2;
       }},
      {"task.terrain.step_count",
       [](SimConfig& c) {
         c.task.Get<TerrainSpec>().step_count = 0;
       }},
      {"task.terrain.step_gap_modules",
       [](SimConfig& c) {
         c.task.Get<TerrainSpec>().step_gap_modules = 101;
       }},
      {"task.terrain.extent_modules = 1000 over cell_modules = 0.25",
       [](SimConfig& c) {
         c.task.Get<TerrainSpec>().extent_modules = 1000;
         c.task.Get<TerrainSpec>().cell_modules = 0.25;
       }},
      {"task.terrain.kind",
       [](SimConfig& c) {
         c.task.Get<TerrainSpec>().kind = static_cast<TerrainKind>(7);
       }},
  };
  for (const auto& [field, mutate] : cases) {
    const std::string task = field.substr(5, field.find('.', 5) - 5);
    std::string name = task;
    for (char& ch : name)
      ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    SimConfig config = WithTask(name);
    EXPECT_EQ(SimConfigError(config), "") << field;
    mutate(config);
    EXPECT_NE(SimConfigError(config).find(field), std::string::npos)
        << field << ": " << SimConfigError(config);
    // An invalid config is an INVALID result naming the field, never a crash.
    const EvaluationResult r = Evaluate(Example("single"), config);
    EXPECT_EQ(r.status, EvalStatus::kInvalid);
    EXPECT_NE(r.reason.find(field), std::string::npos) << r.reason;
  }
  SimConfig unknown;
  unknown.task = TaskOfName("SWIM");  // what a file might name
  const std::string error = SimConfigError(unknown);
  EXPECT_NE(error.find("task.type = \"SWIM\" is not a registered task ("), std::string::npos)
      << error;
  for (const char* name : {"LOCOMOTION", "PUSH", "TARGET", "TERRAIN"})
    EXPECT_NE(error.find(name), std::string::npos) << error;
}

TEST(TaskSettings, TargetsTrialsNeedNoPerturbationTheirBearingsDiffer) {
  SimConfig config = WithTask("TARGET");
  config.trials.count = 2;
  EXPECT_EQ(SimConfigError(config), "");
  config.task.Get<TargetSpec>().bearings_deg = {30};  // one bearing: the trials would repeat
  EXPECT_NE(SimConfigError(config).find("every trial would repeat the nominal one"),
            std::string::npos);
  SimConfig locomotion;
  locomotion.trials.count = 2;
  EXPECT_NE(SimConfigError(locomotion).find("trials.count = 2"), std::string::npos);
}

TEST(TaskSettings, EveryTaskRefusesTheRetiredMultibodyRepresentation) {
  for (const char* name : {"PUSH", "TERRAIN", "TARGET"}) {
    SimConfig config = WithTask(name);
    config.representation = RepresentationOfName("MULTIBODY");
    EXPECT_NE(SimConfigError(config).find("MULTIBODY is retired"), std::string::npos)
        << SimConfigError(config);
  }
}

TEST(TaskSettings, EveryTaskRoundTripsThroughTheSchema) {
  PushSpec push;
  push.box_mass_kg = 2.5;
  push.stages = {{kReachBox, 2.0, 1.5}, {kPushBox, 0.5, 3.0}};
  TargetSpec target;
  target.bearings_deg = {-10, 20};
  target.stages = {{kReachTarget, 3.0, 0.5}};
  TerrainSpec terrain;
  terrain.kind = TerrainKind::kSteps;
  terrain.seed = 99;
  terrain.step_count = 4;
  for (const TaskChoice& task : {TaskChoice::Of(LocomotionSpec{}), TaskChoice::Of(push),
                                 TaskChoice::Of(target), TaskChoice::Of(terrain)}) {
    SimConfig config;
    config.task = task;
    const v1::SimConfig proto = SimConfigToProto(config);
    EXPECT_EQ(SimConfigFromProto(proto).task, task) << task.kind();
    // Only the chosen task's settings are written.
    const int settings =
        proto.task().has_push() + proto.task().has_target() + proto.task().has_terrain();
    EXPECT_EQ(settings, task.kind() == "LOCOMOTION" ? 0 : 1) << task.kind();
  }
  EXPECT_EQ(FindTaskKind("SWIM"), nullptr);
}

// --- The tasks through the simulator -------------------------------------

// The kinds register themselves from objects nothing references; they are
// linked whole (common/ and worker/CMakeLists.txt), so a program has them
// all: each settings kind, and the runtime of each.

// ASSEMBLE with connectors, these settings and 8 s of motion.
SimConfig AssembleConfig(const AssembleSpec& spec = {}) {
  SimConfig config = WithTask("ASSEMBLE");
  config.task = TaskChoice::Of(spec);
  config.connectors.enabled = true;
  config.motion_s = 8;
  return config;
}

// These copies with their footprints touching (gap 0).
AssembleSpec Touching(int copies) {
  AssembleSpec spec;
  spec.copies = copies;
  spec.gap_modules = 0;
  return spec;
}

TEST(Assemble, TwoCopiesStartFaceToFaceTheirPartsTheGapApart) {
  const SimConfig config = AssembleConfig();
  const double s = config.module_size_m;
  RandomCreatureOptions options;
  options.limits = config.Limits();
  Rng rng(41);
  for (int i = 0; i < 12; ++i) {
    const Genome genome = RandomCreature(2 + i % 9, options, rng);
    const PreparedCreature scene = Prepare(genome, config);
    ASSERT_EQ(scene.layout.creatures.size(), 2U);
    ASSERT_EQ(scene.genomes.size(), 2U);
    std::vector<std::vector<Eigen::Vector3d>> corners(2);
    for (const Part& part : scene.layout.parts) {
      const int c = CreatureOfModule(scene.layout, part.module);
      const int orientation = scene.layout.orientation_of_module[static_cast<size_t>(part.module)];
      for (const Eigen::Vector3d& v : ShrunkPartVertices(part.kind, orientation, s, 0.0))
        corners[static_cast<size_t>(c)].push_back(part.module_centre + part.axes * v);
    }
    double nearest = std::numeric_limits<double>::infinity();
    Eigen::Vector2d mean[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
    for (int c = 0; c < 2; ++c) {
      for (const Eigen::Vector3d& p : corners[static_cast<size_t>(c)])
        mean[c] += p.head<2>() / static_cast<double>(corners[static_cast<size_t>(c)].size());
    }
    for (const Eigen::Vector3d& a : corners[0]) {
      for (const Eigen::Vector3d& b : corners[1])
        nearest = std::min(nearest, (a - b).head<2>().norm());
    }
    // At least the gap between the footprints (circles about each copy's
    // axis), which the parts themselves leave more of.
    EXPECT_GE(nearest, 2 * s - 1e-9) << "creature " << i;
    // The second stands ahead (+y) of the first, turned to face it.
    EXPECT_GT(mean[1].y(), mean[0].y());
    EXPECT_NEAR(scene.layout.joints.size(), 2 * scene.OwnLayout(0).joints.size(), 0);
    for (size_t j = 0; j < scene.OwnLayout(1).joints.size(); ++j) {
      const Eigen::Vector3d& own = scene.OwnLayout(1).joints[j].axis;
      const Eigen::Vector3d& turned =
          scene.layout.joints[scene.OwnLayout(0).joints.size() + j].axis;
      EXPECT_LT((turned - Eigen::Vector3d(-own.x(), -own.y(), own.z())).norm(), 1e-12);
    }
  }
}

// A still chain of molecubes along their front faces (y), latching from
// start to start + length latch steps of the motion (length 0: never).
Genome StillChain(int modules, int start, int length) {
  Gene still = SineGene({{0, 0, 0}, {0, 0, 0}});
  still.push_back(start);
  still.push_back(length);
  Genome chain;
  for (int i = 0; i < modules; ++i)
    chain.modules.push_back(Module{ModuleType::kMolecube, 0,
                                   static_cast<uint8_t>(i + 1 < modules ? 1 << kFront : 0), still});
  return chain;
}

// Scene i of a property test: a random creature for even i; for odd i a
// still chain of 4 to 6 (nose to nose with its copy at gap 0: a shorter
// chain's noses stand beyond the capture distance), whose latch
// opens at a random step below latest_start and stays open `length` steps
// (-1: a random length, 0 included, so that some never latch).
Genome RandomOrStillChain(int i, const RandomCreatureOptions& options, int latest_start, int length,
                          Rng& rng) {
  if (i % 2 == 0)
    return RandomCreature(3 + i % 6, options, rng);
  const auto modules = static_cast<int>(rng.UniformInt(4, 6));
  const auto start = static_cast<int>(rng.UniformInt(0, latest_start));
  return StillChain(
      modules, start,
      length >= 0 ? length : static_cast<int>(rng.UniformInt(0, kLatchWindowSteps - 1)));
}

TEST(Assemble, ItsFitnessIsItsStagesRepeatableBitForBit) {
  // Footprints touching. Random creatures seldom find each other in 8 s,
  // so every other one is a still chain, nose to nose with its copy, whose
  // latch opens at a random time (or never) and stays open a random while.
  const AssembleSpec spec = Touching(2);
  const SimConfig config = AssembleConfig(spec);
  RandomCreatureOptions options;
  options.limits = config.Limits();
  Rng rng(5);
  int welded = 0;
  for (int i = 0; i < 24; ++i) {
    const Genome genome = RandomOrStillChain(i, options, 40, -1, rng);
    const EvaluationResult a = Evaluate(genome, config), b = Evaluate(genome, config);
    ASSERT_EQ(a.status, EvalStatus::kOk) << a.reason;
    EXPECT_TRUE(a.SameOutcome(b)) << "creature " << i;
    const double approach = MetricOf(a, "approach"), pairs = MetricOf(a, "pairs_welded_max");
    const double held = MetricOf(a, "group_held_s"), forward = MetricOf(a, "group_forward_modules");
    EXPECT_DOUBLE_EQ(a.fitness, approach + spec.weld_weight * pairs +
                                    spec.hold_weight * held / config.motion_s + forward);
    EXPECT_GE(forward, 0);
    EXPECT_LE(held, config.motion_s);
    if (pairs == 0) {
      EXPECT_LT(approach, 1);
      EXPECT_GE(approach, 0);
      EXPECT_EQ(MetricOf(a, "group_formed_s"), -1);
      EXPECT_EQ(held, 0);
    } else {
      ++welded;
      EXPECT_EQ(pairs, 1);  // two copies make one pair
      EXPECT_EQ(approach, 1);
      EXPECT_EQ(MetricOf(a, "group_copies"), 2);
      EXPECT_GE(MetricOf(a, "captures"), 1);
      // The robot formed at its first capture, as its event says.
      double first_capture = config.motion_s;
      for (const WeldRecord& w : a.welds) {
        if (w.cause == WeldRecord::Cause::kCapture)
          first_capture = std::min(first_capture, w.time_s);
      }
      EXPECT_NEAR(MetricOf(a, "group_formed_s"), first_capture, 1e-9);
    }
    EXPECT_LE(MetricOf(a, "welds_at_end"), pairs);
  }
  std::printf("[figure] %d of 24 creatures welded to their copy\n", welded);
  EXPECT_GE(welded, 6);  // the welded stages are exercised
}

// A still chain of five molecubes along y, latching from the first tick:
// two copies stand nose to nose, their front faces 0.1 module apart with the
// footprints touching, and weld at once, and hold for the whole motion.
TEST(Assemble, TwoStillChainsWeldAtOnceAndHoldToTheEnd) {
  const AssembleSpec spec = Touching(2);
  const SimConfig config = AssembleConfig(spec);
  const Genome chain = StillChain(5, 0, kLatchWindowSteps - 1);  // latching from the first tick
  const EvaluationResult r = Evaluate(chain, config);
  ASSERT_EQ(r.status, EvalStatus::kOk) << r.reason;
  ASSERT_GE(r.welds.size(), 1U);
  EXPECT_EQ(r.welds[0].cause, WeldRecord::Cause::kCapture);
  EXPECT_EQ(r.welds[0].time_s, 0.0);
  // Copy 0's front face welds to copy 1's (its modules numbered after).
  EXPECT_EQ(r.welds[0].latching.face, kFront);
  EXPECT_EQ(r.welds[0].other.face, kFront);
  EXPECT_LT(r.welds[0].latching.module, 5);
  EXPECT_GE(r.welds[0].other.module, 5);
  EXPECT_EQ(MetricOf(r, "pairs_welded_max"), 1);
  EXPECT_EQ(MetricOf(r, "welds_at_end"), 1);
  EXPECT_EQ(MetricOf(r, "group_formed_s"), 0);
  EXPECT_NEAR(MetricOf(r, "group_held_s"), config.motion_s, 1e-9);
  // Still: it walks nowhere, so its fitness is the weld's and the hold's.
  EXPECT_NEAR(r.fitness, 1 + spec.weld_weight + spec.hold_weight, 0.01);
}

TEST(Assemble, APartnerGivenInTheConfigStandsAfterTheCopiesAsItsOwnGenome) {
  RandomCreatureOptions options;
  options.limits = AssembleConfig().Limits();
  Rng rng(23);
  for (int i = 0; i < 10; ++i) {
    AssembleSpec spec;
    spec.copies = 1 + i % 2;
    SimConfig config = AssembleConfig(spec);
    const Genome tested = RandomCreature(2 + i % 5, options, rng);
    config.partners = {RandomCreature(3 + i % 7, options, rng)};
    ASSERT_EQ(SimConfigError(config), "");
    const PreparedCreature scene = Prepare(tested, config);
    ASSERT_EQ(scene.genomes.size(), static_cast<size_t>(spec.copies) + 1);
    EXPECT_EQ(scene.genomes.back(), config.partners[0]);
    const CreatureRange& partner = scene.layout.creatures.back();
    EXPECT_EQ(partner.module_count, static_cast<int>(config.partners[0].modules.size()));
    EXPECT_EQ(scene.layout.creatures.front().module_count, static_cast<int>(tested.modules.size()));
    EXPECT_EQ(partner.first_module, spec.copies * static_cast<int>(tested.modules.size()));
    const EvaluationResult a = Evaluate(tested, config), b = Evaluate(tested, config);
    ASSERT_EQ(a.status, EvalStatus::kOk) << a.reason;
    EXPECT_TRUE(a.SameOutcome(b)) << "scene " << i;
  }
}

TEST(Assemble, APartnerGetsTheTrialsPerturbationAsACopyDoes) {
  SimConfig config = AssembleConfig(Touching(1));
  config.trials.count = 3;
  config.trials.mass_range = 0.2;
  RandomCreatureOptions options;
  options.limits = config.Limits();
  Rng rng(31);
  const Genome tested = RandomCreature(4, options, rng);
  config.partners = {RandomCreature(7, options, rng)};
  const PreparedCreature nominal = Prepare(tested, config, 0);
  for (int trial = 1; trial < 3; ++trial) {
    const PreparedCreature perturbed = Prepare(tested, config, trial);
    const TrialPerturbation p = DrawTrial(config, trial);
    ASSERT_EQ(perturbed.layout.parts.size(), nominal.layout.parts.size());
    for (size_t i = 0; i < nominal.layout.parts.size(); ++i) {
      const Part& part = nominal.layout.parts[i];
      const CreatureRange& creature =
          nominal.layout
              .creatures[static_cast<size_t>(CreatureOfModule(nominal.layout, part.module))];
      const double scale = p.mass_scales[static_cast<size_t>(part.module - creature.first_module)];
      EXPECT_EQ(perturbed.layout.parts[i].mass.mass, part.mass.mass * scale)
          << "trial " << trial << ", part " << i;
    }
  }
}

TEST(Assemble, ACopyGivenAsAPartnerMakesTheSameSceneBitForBit) {
  // Two copies, or one and the same genome given in the config's text: the
  // same scene, the same fitness and events to the bit.
  const SimConfig copies = AssembleConfig(Touching(2));
  RandomCreatureOptions options;
  options.limits = copies.Limits();
  Rng rng(29);
  int welded = 0;
  for (int i = 0; i < 8; ++i) {
    // Random creatures, and still chains that weld at a random time.
    const Genome genome = RandomOrStillChain(i, options, 20, kLatchWindowSteps - 1, rng);
    SimConfig given = AssembleConfig(Touching(1));
    given.partners = {genome};
    std::string text;
    ASSERT_TRUE(google::protobuf::TextFormat::PrintToString(SimConfigToProto(given), &text));
    given = ParseSimConfig(text, "given");
    const EvaluationResult a = Evaluate(genome, copies), b = Evaluate(genome, given);
    ASSERT_EQ(a.status, EvalStatus::kOk) << a.reason;
    EXPECT_TRUE(a.SameOutcome(b)) << "creature " << i;
    EXPECT_EQ(a.welds.size(), b.welds.size()) << "creature " << i;
    welded += a.welds.empty() ? 0 : 1;
  }
  EXPECT_GE(welded, 4);
}

TEST(Assemble, ACopyAndAPartnerWeldWhicheverLatchesAndNeverIfNeitherDoes) {
  SimConfig config = AssembleConfig(Touching(1));
  // The partner never latches: the copy under test latches onto it.
  config.partners = {StillChain(5, 0, 0)};
  const EvaluationResult latched = Evaluate(StillChain(5, 0, kLatchWindowSteps - 1), config);
  ASSERT_EQ(latched.status, EvalStatus::kOk) << latched.reason;
  ASSERT_GE(latched.welds.size(), 1U);
  EXPECT_LT(latched.welds[0].latching.module, 5);  // the copy under test latches
  EXPECT_GE(latched.welds[0].other.module, 5);     // onto the partner
  EXPECT_EQ(MetricOf(latched, "pairs_welded_max"), 1);
  EXPECT_EQ(MetricOf(latched, "welds_at_end"), 1);
  // Only the partner latches: it runs its own genes, and welds onto the copy.
  config.partners = {StillChain(5, 0, kLatchWindowSteps - 1)};
  const EvaluationResult partner_latched = Evaluate(StillChain(5, 0, 0), config);
  ASSERT_EQ(partner_latched.status, EvalStatus::kOk) << partner_latched.reason;
  ASSERT_GE(partner_latched.welds.size(), 1U);
  EXPECT_GE(partner_latched.welds[0].latching.module, 5);  // the partner latches
  EXPECT_LT(partner_latched.welds[0].other.module, 5);     // onto the copy under test
  // Neither latches: the same bodies face to face, and nothing welds.
  config.partners = {StillChain(5, 0, 0)};
  const EvaluationResult neither = Evaluate(StillChain(5, 0, 0), config);
  ASSERT_EQ(neither.status, EvalStatus::kOk) << neither.reason;
  EXPECT_TRUE(neither.welds.empty());
  EXPECT_EQ(MetricOf(neither, "pairs_welded_max"), 0);
  EXPECT_LT(neither.fitness, 1);
}

TEST(Tasks, EveryBuiltInTaskIsRegisteredWithItsRuntime) {
  // Tests of this binary register kinds of their own, named TEST_*.
  std::vector<std::string> built_in;
  for (const std::string& name : TaskKindNames()) {
    if (!name.starts_with("TEST_"))
      built_in.push_back(name);
  }
  EXPECT_EQ(built_in, KindsOfSettingsFiles("common/tasks"));
  for (const std::string& name : built_in) {
    SimConfig config;
    config.task = TaskOfName(name);
    EXPECT_NE(MakeTask(config, 0), nullptr) << name;
  }
}

TEST(Tasks, EveryTaskIsRepeatableBitForBitAndReportsItsMetricsSorted) {
  const std::map<std::string, std::set<std::string>> names = {
      {"LOCOMOTION", {"dx_modules", "dy_modules"}},
      {"PUSH", {"box_dx_modules", "box_dy_modules", "dx_modules", "dy_modules"}},
      {"TARGET", {"bearing_deg", "dx_modules", "dy_modules", "final_distance_modules"}},
      {"TERRAIN", {"dx_modules", "dy_modules", "dz_modules"}},
  };
  RandomCreatureOptions options;
  Rng rng(23);
  for (const auto& [type, expected] : names) {
    SimConfig config = WithTask(type);
    config.motion_s = 6;
    for (int i = 0; i < 6; ++i) {
      const Genome genome = RandomCreature(4 + i, options, rng);
      const EvaluationResult a = Evaluate(genome, config), b = Evaluate(genome, config);
      ASSERT_EQ(a.status, EvalStatus::kOk) << type << ": " << a.reason;
      EXPECT_TRUE(a.SameOutcome(b)) << type << " creature " << i;
      std::set<std::string> got;
      for (size_t m = 0; m < a.metrics.size(); ++m) {
        got.insert(a.metrics[m].name);
        if (m > 0) {
          EXPECT_LT(a.metrics[m - 1].name, a.metrics[m].name);
        }
      }
      EXPECT_EQ(got, expected) << type;
    }
  }
}

}  // namespace
}  // namespace molecube::sim
