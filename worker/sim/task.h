// The task seam: what the creature is asked to do and the scene it does it
// in. The simulator (simulator.h) builds the task of the config for each
// trial; the task lays its ground before the creature is placed, adds its
// bodies once the creature has settled, observes every motion step and
// scores the run, with a few named metrics beside the fitness. It knows
// nothing else of the task.
//
// One file pair per task under worker/sim/tasks/, each registering itself
// by its kind's name; its settings register in common/tasks/
// (common/task_spec.h); docs/tasks.md describes each.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/evaluation.h"
#include "common/genome.h"
#include "common/sim_config.h"
#include "worker/sim/creature_layout.h"
#include "worker/sim/creature_world.h"
#include "worker/sim/ground_surface.h"

namespace molecube::sim {

struct TaskScore {
  double fitness = 0.0;
  std::vector<Metric> metrics;  // any order; the simulator sorts them by name
};

// A goal of the task's scene that is no body: a slot a block should fill
// (BUILD's), drawn as a ghost cube.
struct GoalSlot {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // its centre and axes, world
  Eigen::Vector3d size = Eigen::Vector3d::Ones();          // edge lengths (m)
};

class Task {
 public:
  virtual ~Task() = default;

  // How far above z = 0 the creature's lowest face must start (m) to clear
  // the task's ground, beyond the usual clearance.
  virtual double StartLift() const { return 0.0; }
  // The ground under the creature as assembled; nullptr: the plane z = 0.
  // Called once, before the world is built.
  virtual std::shared_ptr<const GroundSurface> Ground(const CreatureLayout& layout) {
    (void)layout;
    return nullptr;
  }
  // The creatures of the task's scene, in order: the genome under test
  // alone (the default), or several, copies of it or genomes the config
  // gives. Called once, before any layout is built.
  virtual std::vector<Genome> SceneGenomes(const Genome& tested) const { return {tested}; }
  // Where each of the scene's creatures stands, one pose per layout (each
  // as BuildLayout places a lone creature: centred on the origin, its
  // lowest face at the start height), for a scene of two or more; a rigid
  // transform of the world, which must keep each creature above the ground.
  virtual std::vector<Eigen::Isometry3d> Place(const std::vector<CreatureLayout>& layouts) const {
    return std::vector<Eigen::Isometry3d>(layouts.size(), Eigen::Isometry3d::Identity());
  }
  // At the end of the rest phase (before the first motion step): note the
  // start, add the task's bodies to the world.
  virtual void Begin(const CreatureLayout& layout, CreatureWorld& world) = 0;
  // After every motion step: "" while the task's bodies are sane, else why
  // the run is UNSTABLE.
  virtual std::string Observe(const CreatureLayout& layout, const CreatureWorld& world) {
    (void)layout;
    (void)world;
    return "";
  }
  // The task's two sensor values for the joint's module (Sensors::TaskSensors),
  // during the motion phase; zeros by default.
  virtual std::array<double, 2> Sense(const CreatureLayout& layout, const CreatureWorld& world,
                                      int joint) const {
    (void)layout;
    (void)world;
    (void)joint;
    return {0.0, 0.0};
  }
  // At the end of the motion phase.
  virtual TaskScore Score(const CreatureLayout& layout, const CreatureWorld& world) const = 0;
  // The fitness were the motion to end now, after any motion step: the
  // viewer's running score, so that no fitness is written twice. Default:
  // Score's, for a task that scores the world as it is at the end (all the
  // built-in ones); a task that accumulates over the motion overrides it.
  virtual double ScoreSoFar(const CreatureLayout& layout, const CreatureWorld& world) const {
    return Score(layout, world).fitness;
  }
  // The stage the task is in now, after any motion step, for the viewer's
  // overlay: "" for a task of one stage (ASSEMBLE has several; PUSH and
  // TARGET when their settings list stages).
  virtual std::string Stage() const { return ""; }
  // A point the viewer marks, once begun (world, m): TARGET's target,
  // PUSH's box's centre where it was placed.
  virtual std::optional<Eigen::Vector3d> Marker() const { return std::nullopt; }
  // The scene's goal slots, once begun: none by default.
  virtual std::vector<GoalSlot> GoalSlots() const { return {}; }
  // By box (CreatureWorld::AddBox's index), whether the task counts it as
  // placed now, for the viewer: none by default.
  virtual std::vector<bool> PlacedBoxes(const CreatureWorld& world) const {
    (void)world;
    return {};
  }
};

// Builds the task of config.task for trial `trial` (a task may vary with
// the trial, as TARGET's bearing does).
using TaskFactory = std::function<std::unique_ptr<Task>(const SimConfig& config, int trial)>;

// The registered task of config.task's kind. Precondition: SimConfigError
// (config) is "" and the kind's runtime is registered (every kind whose
// settings register in common/tasks/ has its runtime in tasks/).
std::unique_ptr<Task> MakeTask(const SimConfig& config, int trial);
// Adds (or replaces) the runtime of the task kind of this name (its
// settings' TaskKind::name); returns true, for a registrar at namespace
// scope in the task's file, which worker/CMakeLists.txt links whole. Not
// thread-safe: before main, or in a test before any evaluation.
bool RegisterTask(const std::string& name, TaskFactory factory);

}  // namespace molecube::sim
