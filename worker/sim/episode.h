// One trial's simulation, a physics step at a time: the rest phase (the
// motors hold their rest angles), then the motion phase (the controller
// drives them at its own ticks, the servos between), checked for sanity
// after every step and scored by the task at the end. Evaluate
// (simulator.h) runs an episode to its end; a driver from outside (the
// Python package's CreatureEnv) steps one with an EXTERNAL controller,
// giving the motors' commands itself at each tick.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "common/evaluation.h"
#include "common/genome.h"
#include "common/sim_config.h"
#include "common/trials.h"
#include "worker/sim/controller.h"
#include "worker/sim/servo_loop.h"
#include "worker/sim/simulator.h"

namespace molecube::sim {

// Why the trial cannot be simulated (a bad genome, config or trial), or "".
// An EXTERNAL controller (common/controllers/external_genes.h) can only be
// driven from outside: without `driven`, that is a reason too.
std::string WhyNotEvaluable(const Genome& genome, const SimConfig& nominal, int trial,
                            bool driven = false);

// The trial's creature in a fresh world, as an episode builds it (Prepare).
PreparedCreature BuildTrial(const Genome& genome, const SimConfig& trial_config,
                            const TrialPerturbation& perturbation);

class Episode {
 public:
  // Precondition: WhyNotEvaluable(genome, nominal, trial, driven) is "",
  // with driven true for an EXTERNAL controller.
  Episode(const Genome& genome, const SimConfig& nominal, int trial);
  Episode(const Episode&) = delete;
  Episode& operator=(const Episode&) = delete;

  // One physics step; false once the trial has ended: after its last step,
  // or at the step that was not sane (the result is then UNSTABLE).
  bool Step();
  bool ended() const { return ended_; }
  // Physics steps taken, rest and motion together.
  int steps() const { return step_; }
  int rest_steps() const { return rest_steps_; }
  int total_steps() const { return total_steps_; }
  // Whether the next step starts a control tick (of either phase).
  bool AtTick() const;
  bool InMotion() const { return step_ >= rest_steps_; }
  // With an EXTERNAL controller: the velocity (rad/s) every joint's motor
  // is commanded from the next motion tick on, in layout.joints order,
  // clamped to the controller's max_velocity_rad_s (external_controller.h).
  // Precondition: an EXTERNAL controller; one value per joint, each finite.
  // With connectors, `latches` gives each joint's molecube's latch (1 on).
  void SetCommands(std::span<const double> velocities, std::span<const uint8_t> latches = {});
  // Calls `read` with the sensors the next tick's controller reads: the
  // encoders' velocities since the last tick, the task's sensors, the time.
  void PeekSensors(const std::function<void(const Sensors&)>& read) const;
  // The task's fitness so far (Task::ScoreSoFar): 0 while resting.
  double ScoreSoFar() const;
  // The motors' commands of the last tick (rad/s, before the servo loops):
  // the rest phase's hold, then the controller's.
  const std::vector<double>& Commands() const { return targets_; }
  // With connectors: the latch commands of the last motion tick (1 on), by
  // joint; all 0 before the motion and without connectors.
  const std::vector<uint8_t>& LatchCommands() const { return latches_; }
  // The result: the task's score once the last step is done, UNSTABLE with
  // the step and the reason when a step was not sane. Precondition: ended().
  EvaluationResult Result();

  const CreatureLayout& layout() const { return creature_.layout; }
  const CreatureWorld& world() const { return *creature_.world; }
  const Task& task() const { return *creature_.task; }
  // The trial's config: the nominal one with the trial's perturbation.
  const SimConfig& config() const { return config_; }

 private:
  // Each joint's encoder as the controller reads it at its ticks: the angle
  // at the last tick, and the velocity since (Sensors::JointVelocity).
  struct Encoders {
    std::vector<double> angles, velocities;
    int tick_step = 0;
    void Start(const CreatureWorld& world, size_t joints);
    // At the tick of `step`.
    void Read(const CreatureWorld& world, int step, double time_step_s);
  };

  void Tick(bool resting, int phase_step);

  int trial_;
  TrialPerturbation perturbation_;
  SimConfig config_;
  PreparedCreature creature_;
  bool external_;  // an EXTERNAL controller: the commands come from SetCommands
  int rest_steps_, total_steps_, steps_per_tick_;
  double max_velocity_, control_period_s_;
  std::vector<std::unique_ptr<Controller>> controllers_;
  std::vector<double> rest_angles_, targets_;
  Eigen::Vector3d gravity_direction_;
  Encoders encoders_;
  ServoLoop servo_;
  std::vector<uint8_t> latches_;
  int step_ = 0;
  bool ended_ = false;
  std::string unstable_;  // why a step was not sane; "" while every step was
  uint32_t steps_simulated_ = 0;
};

}  // namespace molecube::sim
