// The controller seam, runtime side: what drives the motors during the
// motion phase. At each control tick the simulator loop hands the
// controller the sensors and takes one target velocity per joint; it knows nothing else of
// the controller. The gene side (what a gene holds, its ranges, how it is
// drawn and mutated) is common/controller.h.
//
// One file per controller under worker/sim/controllers/, which registers
// its runtime under its kind's name (RegisterControllerRuntime); a test can
// register its own (tests/worker/controller_test.cc).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "common/genome.h"
#include "common/sim_config.h"
#include "worker/sim/creature_layout.h"
#include "worker/sim/creature_world.h"
#include "worker/sim/task.h"

namespace molecube::sim {

// The modules' internal sensors at one step (the paper's: position,
// orientation, velocities, motor angle and velocity), read from the world
// on demand, so a controller pays only for what it reads. Every value is a
// function of the world's state alone: deterministic.
class Sensors {
 public:
  // gravity_direction: GravityDirection(config), computed once per
  // evaluation; task: what fills the task sensors (none: zeros);
  // tick_velocities: each joint's velocity as its encoder gives it at this
  // tick (the simulator's, see JointVelocity; empty: the world's own).
  Sensors(const CreatureLayout& layout, const CreatureWorld& world,
          const Eigen::Vector3d& gravity_direction, double time_s, const Task* task = nullptr,
          std::span<const double> tick_velocities = {});
  // Simulated time (s) since the motion phase began.
  double time_s() const { return time_s_; }
  // The joint's angle (rad) and velocity (rad/s) of its "+" half relative
  // to its "-" half, about the joint axis. In an evaluation the velocity is
  // the angle's change since the last control tick over the time between:
  // what a controller that reads its encoder at its own ticks knows. The
  // instantaneous velocity jumps at every impact, and which side of one a
  // tick samples depends on the physics step, so a controller fed with it
  // is fed the integrator's choices (NEURAL's evolved gaits did not
  // converge in the step); the mean over the period converges with the
  // trajectory.
  double JointAngle(int joint) const;
  double JointVelocity(int joint) const;
  // Gravity's direction (unit) in the axes of the joint's "-" half (world
  // axes at assembly): what an accelerometer at rest reads.
  Eigen::Vector3d Gravity(int joint) const;
  // The task's sensors of the joint's module (Task::Sense), e.g. TARGET's
  // bearing. The locomotion task has none: zeros.
  std::array<double, 2> TaskSensors(int joint) const;
  // With connectors (CreatureWorld::SenseConnectors): whether one of the
  // joint's module's free faces meets another body's within the capture
  // tolerances, and whether one of its faces is welded. False without
  // them. Read from the world once per tick, at the first call.
  bool Touching(int joint) const;
  bool Latched(int joint) const;
  // The same sensors as one creature of a scene sees them (scene_layout.h):
  // its joints numbered from 0, as its own controller numbers them.
  Sensors OfCreature(const CreatureRange& creature) const;

 private:
  const CreatureLayout& layout_;
  const CreatureWorld& world_;
  Eigen::Vector3d gravity_world_;  // unit
  double time_s_;
  const Task* task_;
  std::span<const double> tick_velocities_;
  int first_joint_ = 0;  // of the creature, in the layout's numbering
  // The layout's index of the creature's joint.
  size_t JointIndex(int joint) const {
    return static_cast<size_t>(first_joint_) + static_cast<size_t>(joint);
  }
  // The connector sensors, read once per tick at the first call and shared
  // by the tick's creatures; made only when needed, so that a run without
  // connectors allocates nothing per tick.
  struct ConnectorReadings {
    bool sensed = false;
    std::vector<uint8_t> touching, latched;  // by module
  };
  const ConnectorReadings& SenseConnectors() const;
  mutable std::shared_ptr<ConnectorReadings> readings_;
};

// Gravity's direction in the world (unit; zero without gravity), the
// ground's slope included.
Eigen::Vector3d GravityDirection(const SimConfig& config);

class Controller {
 public:
  virtual ~Controller() = default;
  // The target velocity (rad/s) of every joint, in layout.joints order,
  // held until the next tick. Called once per control tick of the motion
  // phase (SimConfig::control), in tick order, whatever the physics step.
  virtual void Targets(const Sensors& sensors, std::span<double> targets) = 0;
  // With connectors (SimConfig::connectors, docs/reconfiguration.md): the
  // latch command of every joint's molecube, 1 on and 0 off, in
  // layout.joints order, held until the next tick. Called right after
  // Targets at every tick, only with connectors on, whose controllers all
  // have latch genes (ControllerGenes::LatchGeneSize); the default latches
  // nothing.
  virtual void Latches(const Sensors& sensors, std::span<uint8_t> latches) {
    (void)sensors;
    std::fill(latches.begin(), latches.end(), uint8_t{0});
  }
};

// Builds the controller of a valid genome (its genes are the config's
// controller's) for its layout.
using ControllerFactory = std::function<std::unique_ptr<Controller>(
    const Genome& genome, const CreatureLayout& layout, const SimConfig& config)>;

// The registered runtime of config.controller, for this creature.
// Precondition: registered, and the genome valid under config.
std::unique_ptr<Controller> MakeController(const Genome& genome, const CreatureLayout& layout,
                                           const SimConfig& config);
// Adds (or replaces) the runtime of the controller kind of this name;
// returns true, for a registrar at namespace scope in a file linked whole
// (worker/CMakeLists.txt). Not thread-safe: before main, or in a test
// before any evaluation.
bool RegisterControllerRuntime(std::string_view name, ControllerFactory factory);
// The registered runtime of this name, or nullptr.
const ControllerFactory* FindControllerRuntime(std::string_view name);

}  // namespace molecube::sim
