// Scenes of several creatures (worker/sim/scene_layout.h, Task::SceneGenomes):
// the combined layout is each creature's own, moved; each creature has its
// own controller and its own tree in the world; and a creature far from the
// others moves as it does alone, turned or not.
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "common/random_creature.h"
#include "common/rng.h"
#include "common/task_spec.h"
#include "worker/sim/creature_world.h"
#include "worker/sim/scene_layout.h"
#include "worker/sim/simulator.h"
#include "worker/sim/task.h"

namespace molecube::sim {
namespace {

Eigen::Isometry3d Turned(double yaw_rad, const Eigen::Vector3d& shift) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = shift;
  return pose;
}

TEST(CombineLayouts, EachCreatureIsItsOwnLayoutMoved) {
  const SimConfig config;
  Rng rng(20261224);
  RandomCreatureOptions options;
  for (int i = 0; i < 40; ++i) {
    const Genome a = RandomCreature(1 + i % 12, options, rng);
    const Genome b = RandomCreature(1 + (i * 7) % 12, options, rng);
    const std::vector<CreatureLayout> own = {BuildLayout(a, config, 0.001),
                                             BuildLayout(b, config, 0.001)};
    const std::vector<Eigen::Isometry3d> poses = {
        Turned(2 * std::numbers::pi * rng.UniformReal(), Eigen::Vector3d(rng.UniformReal(), 0, 0)),
        Turned(2 * std::numbers::pi * rng.UniformReal(), Eigen::Vector3d(0, 3, 0))};
    const CreatureLayout scene = CombineLayouts(own, poses);
    ASSERT_EQ(scene.creatures.size(), 2U);
    ASSERT_EQ(scene.parts.size(), own[0].parts.size() + own[1].parts.size());
    ASSERT_EQ(scene.joints.size(), own[0].joints.size() + own[1].joints.size());
    ASSERT_EQ(scene.group_count, own[0].group_count + own[1].group_count);
    ASSERT_EQ(scene.free_faces.size(), own[0].free_faces.size() + own[1].free_faces.size());
    size_t part = 0, joint = 0, face = 0;
    for (int c = 0; c < 2; ++c) {
      const CreatureRange& range = scene.creatures[static_cast<size_t>(c)];
      const CreatureLayout& one = own[static_cast<size_t>(c)];
      const Eigen::Isometry3d& pose = poses[static_cast<size_t>(c)];
      EXPECT_EQ(range.module_count, static_cast<int>(one.parts_of_module.size()));
      EXPECT_EQ(range.joint_count, static_cast<int>(one.joints.size()));
      for (const Part& p : one.parts) {
        const Part& moved = scene.parts[part++];
        EXPECT_EQ(moved.module, p.module + range.first_module);
        EXPECT_EQ(moved.group, p.group + range.first_group);
        EXPECT_EQ(CreatureOfModule(scene, moved.module), c);
        EXPECT_LT((moved.module_centre - pose * p.module_centre).norm(), 1e-12);
        EXPECT_LT((moved.mass.centroid - pose * p.mass.centroid).norm(), 1e-12);
        // The inertia turns with the part: its invariants hold.
        EXPECT_NEAR(moved.mass.inertia.trace(), p.mass.inertia.trace(), 1e-15);
        EXPECT_NEAR(moved.mass.inertia.determinant(), p.mass.inertia.determinant(), 1e-20);
        EXPECT_LT((moved.axes - pose.linear()).norm(), 1e-12);
      }
      for (const Joint& j : one.joints) {
        const Joint& moved = scene.joints[joint++];
        EXPECT_EQ(moved.module, j.module + range.first_module);
        EXPECT_LT((moved.anchor - pose * j.anchor).norm(), 1e-12);
        EXPECT_LT((moved.axis - pose.linear() * j.axis).norm(), 1e-12);
      }
      for (const FreeFace& f : one.free_faces) {
        const FreeFace& moved = scene.free_faces[face++];
        EXPECT_EQ(moved.face, f.face);  // the module's own face, whatever its turn
        EXPECT_LT((moved.normal - pose.linear() * f.normal).norm(), 1e-12);
      }
    }
    // Joined within each creature, never across.
    const int first_b = scene.creatures[1].first_module;
    for (int m = 0; m < first_b; ++m) {
      for (int k = first_b; k < static_cast<int>(scene.joined.size()); ++k)
        ASSERT_FALSE(scene.joined[static_cast<size_t>(m)][static_cast<size_t>(k)]);
    }
  }
}

// A scene task for the test: the genome under test alone at the origin, and
// a copy of it far away, turned.
constexpr const char* kApartKind = "TEST_TWO_APART";
constexpr double kApartYaw = std::numbers::pi / 2;

struct ApartSettings {
  static constexpr const char* kKind = kApartKind;
  friend bool operator==(const ApartSettings&, const ApartSettings&) = default;
};

class TwoApartTask final : public Task {
 public:
  explicit TwoApartTask(const SimConfig& config) : config_(config) {}
  std::vector<Genome> SceneGenomes(const Genome& tested) const override { return {tested, tested}; }
  std::vector<Eigen::Isometry3d> Place(const std::vector<CreatureLayout>&) const override {
    return {Eigen::Isometry3d::Identity(),
            Turned(kApartYaw, Eigen::Vector3d(60 * config_.module_size_m, 0, 0))};
  }
  void Begin(const CreatureLayout&, CreatureWorld&) override {}
  TaskScore Score(const CreatureLayout&, const CreatureWorld&) const override { return {}; }

 private:
  const SimConfig config_;
};

const bool kApartRegistered =
    RegisterTaskKind({.name = kApartKind,
                      .defaults =
                          [] {
                            return TaskChoice::Of(ApartSettings{});
                          }}) &&
    RegisterTask(kApartKind, [](const SimConfig& config, int) -> std::unique_ptr<Task> {
      return std::make_unique<TwoApartTask>(config);
    });

// The centre of mass of each creature of the layout (world, m).
std::vector<Eigen::Vector3d> Centres(const CreatureLayout& layout, const CreatureWorld& world) {
  std::vector<double> group_mass(static_cast<size_t>(layout.group_count), 0.0);
  for (const Part& part : layout.parts)
    group_mass[static_cast<size_t>(part.group)] += part.mass.mass;
  std::vector<Eigen::Vector3d> centres;
  for (const CreatureRange& creature : layout.creatures) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double mass = 0;
    for (int g = creature.first_group; g < creature.first_group + creature.group_count; ++g) {
      sum += group_mass[static_cast<size_t>(g)] * world.Group(g).com;
      mass += group_mass[static_cast<size_t>(g)];
    }
    centres.push_back(sum / mass);
  }
  return centres;
}

// Each step's centres of mass, of every creature of the scene.
std::vector<std::vector<Eigen::Vector3d>> Trajectory(const Genome& genome,
                                                     const SimConfig& config) {
  const PreparedCreature prepared = Prepare(genome, config);
  std::vector<std::vector<Eigen::Vector3d>> steps;
  const EvaluationResult result =
      Evaluate(genome, config, 0, [&](int, const CreatureWorld& world, const Task&) {
        steps.push_back(Centres(prepared.layout, world));
      });
  EXPECT_EQ(result.status, EvalStatus::kOk) << result.reason;
  return steps;
}

TEST(Scene, ACreatureFarFromTheOtherMovesAsItDoesAlone) {
  ASSERT_TRUE(kApartRegistered);
  SimConfig alone;
  alone.rest_s = 1.0;
  alone.motion_s = 2.0;
  SimConfig apart = alone;
  apart.task = TaskOfName(kApartKind);
  Rng rng(7);
  RandomCreatureOptions options;
  double worst_same = 0, worst_turned_landing = 0, worst_turned = 0, travel = 0;
  // Every creature has landed and stands on its contacts within a third of
  // a second of its start, 1% of a module above the ground.
  const size_t landing_steps = 20;
  for (int i = 0; i < 6; ++i) {
    const Genome genome = RandomCreature(3 + i, options, rng);
    const auto lone = Trajectory(genome, alone);
    const auto scene = Trajectory(genome, apart);
    ASSERT_EQ(lone.size(), scene.size());
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(kApartYaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (size_t s = 0; s < lone.size(); ++s) {
      const Eigen::Vector3d d = lone[s][0] - lone[0][0];
      worst_same = std::max(worst_same, (scene[s][0] - scene[0][0] - d).norm());
      const double turned = (turn.transpose() * (scene[s][1] - scene[0][1]) - d).norm();
      (s < landing_steps ? worst_turned_landing : worst_turned) =
          std::max(s < landing_steps ? worst_turned_landing : worst_turned, turned);
      travel = std::max(travel, d.norm());
    }
  }
  std::printf(
      "[figure] largest COM travel %.4g m; the copy at the origin departs from the lone "
      "creature by %.3g m; the turned copy by %.3g m as it lands, %.3g m after\n",
      travel, worst_same, worst_turned_landing, worst_turned);
  // Its own tree, its own rows: the copy at the origin is solved bit for bit
  // as the lone creature is.
  EXPECT_EQ(worst_same, 0.0);
  // The turned one meets the ground in other axes (its friction's tangent
  // directions, Bullet's contact order), so it is the lone one turned up to
  // rounding: a wrongly turned part would put it millimetres off as it
  // lands. Later chaos grows that rounding (to centimetres over 3 s for a
  // creature that tumbles as it settles), which is a figure, not a test.
  EXPECT_LT(worst_turned_landing, 1e-4);  // a tenth of a millimetre: 0.1% of a module
}

// A scene task for the test: a copy of the genome under test standing
// above it, 1.5 modules higher than a lone creature starts.
constexpr const char* kStackedKind = "TEST_STACKED";

struct StackedSettings {
  static constexpr const char* kKind = kStackedKind;
  friend bool operator==(const StackedSettings&, const StackedSettings&) = default;
};

class StackedTask final : public Task {
 public:
  explicit StackedTask(const SimConfig& config) : config_(config) {}
  std::vector<Genome> SceneGenomes(const Genome& tested) const override { return {tested, tested}; }
  std::vector<Eigen::Isometry3d> Place(const std::vector<CreatureLayout>&) const override {
    return {Eigen::Isometry3d::Identity(),
            Turned(0, Eigen::Vector3d(0, 0, 1.5 * config_.module_size_m))};
  }
  void Begin(const CreatureLayout&, CreatureWorld&) override {}
  TaskScore Score(const CreatureLayout&, const CreatureWorld&) const override { return {}; }

 private:
  const SimConfig config_;
};

const bool kStackedRegistered =
    RegisterTaskKind({.name = kStackedKind,
                      .defaults =
                          [] {
                            return TaskChoice::Of(StackedSettings{});
                          }}) &&
    RegisterTask(kStackedKind, [](const SimConfig& config, int) -> std::unique_ptr<Task> {
      return std::make_unique<StackedTask>(config);
    });

TEST(Scene, CreaturesCollideWithEachOtherWhateverSelfCollisionSays) {
  ASSERT_TRUE(kStackedRegistered);
  // One molecube dropped onto another: it lands on it and stays there,
  // its centre a module above the lower one's, self-collision on or off.
  SimConfig config;
  config.task = TaskOfName(kStackedKind);
  config.rest_s = 2.0;
  config.motion_s = 0.1;
  Rng rng(11);
  const Genome cube = RandomCreature(1, RandomCreatureOptions{}, rng);
  for (const bool self_collision : {true, false}) {
    config.self_collision = self_collision;
    const auto steps = Trajectory(cube, config);
    ASSERT_FALSE(steps.empty());
    const double s = config.module_size_m;
    const Eigen::Vector3d lower = steps.back()[0], upper = steps.back()[1];
    std::printf(
        "[figure] self_collision %s: the upper cube's centre %.4f modules above the lower's\n",
        self_collision ? "on" : "off", (upper.z() - lower.z()) / s);
    EXPECT_NEAR((upper.z() - lower.z()) / s, 1.0, 0.05) << "self_collision " << self_collision;
    EXPECT_NEAR(lower.z() / s, 0.5, 0.05);
  }
}

}  // namespace
}  // namespace molecube::sim
