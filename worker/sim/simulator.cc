#include "worker/sim/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "common/controller.h"
#include "common/trials.h"
#include "common/validity.h"
#include "worker/sim/controller.h"
#include "worker/sim/scene_layout.h"
#include "worker/sim/servo_loop.h"
#include "worker/sim/weld_parts.h"

namespace molecube::sim {

namespace {

// The creature starts this far above the ground (fraction of the module
// size): just clear of it, so it does not start in contact.
constexpr double kLiftFraction = 0.01;

// While resting, the motors hold their rest angle (0, or the trial's) with
// a proportional velocity command: v = -gain * (angle - rest angle) (1/s).
constexpr double kHoldGain = 10.0;

// "" while every group is sane; else why not.
std::string Instability(const CreatureLayout& layout, const CreatureWorld& world,
                        const SimConfig& config) {
  const double max_height = config.max_height_modules * config.module_size_m;
  const double min_height = -config.sink_limit_modules * config.module_size_m;
  for (int g = 0; g < layout.group_count; ++g) {
    const GroupState s = world.Group(g);
    if (!s.com.allFinite() || !s.linear_velocity.allFinite()) {
      return fmt::format("group {}: position or velocity is not finite", g);
    }
    if (s.linear_velocity.norm() > config.max_speed_m_s) {
      return fmt::format("group {}: speed {:.1f} m/s above {} m/s", g, s.linear_velocity.norm(),
                         config.max_speed_m_s);
    }
    if (s.com.z() > max_height) {
      return fmt::format("group {}: {:.2f} m above the ground, above the bound of {} modules", g,
                         s.com.z(), config.max_height_modules);
    }
    if (s.com.z() < min_height) {
      return fmt::format("group {}: sank {:.3f} m below the ground", g, -s.com.z());
    }
  }
  return "";
}

PreparedCreature Build(const Genome& genome, const SimConfig& trial_config,
                       const TrialPerturbation& perturbation) {
  PreparedCreature creature;
  creature.task = MakeTask(trial_config, perturbation.trial);
  creature.genomes = creature.task->SceneGenomes(genome);
  const double lift = kLiftFraction * trial_config.module_size_m + creature.task->StartLift();
  std::vector<CreatureLayout> layouts;
  for (const Genome& one : creature.genomes) {
    CreatureLayout& layout = layouts.emplace_back(BuildLayout(one, trial_config, lift));
    // A scene's creatures share the trial's physics: module k of each
    // (copy or partner) gets module k's mass scale.
    for (Part& part : layout.parts) {
      const double scale = perturbation.mass_scales[static_cast<size_t>(part.module)];
      part.mass.mass *= scale;
      part.mass.inertia *= scale;
    }
  }
  if (layouts.size() == 1) {
    creature.layout = std::move(layouts.front());
  } else {
    creature.layout = CombineLayouts(layouts, creature.task->Place(layouts));
    creature.own_layouts = std::move(layouts);
  }
  creature.ground = creature.task->Ground(creature.layout);
  creature.world = BuildWorld(creature.layout, trial_config, creature.ground.get());
  return creature;
}

// Each creature's own controller, for its own layout.
std::vector<std::unique_ptr<Controller>> MakeControllers(const PreparedCreature& creature,
                                                         const SimConfig& config) {
  std::vector<std::unique_ptr<Controller>> controllers;
  for (size_t c = 0; c < creature.genomes.size(); ++c)
    controllers.push_back(MakeController(creature.genomes[c], creature.OwnLayout(c), config));
  return controllers;
}

// Every joint's rest angle in the trial: its module's, in its own creature.
std::vector<double> RestAngles(const CreatureLayout& layout,
                               const TrialPerturbation& perturbation) {
  std::vector<double> angles;
  for (const Joint& joint : layout.joints) {
    const CreatureRange& creature =
        layout.creatures[static_cast<size_t>(CreatureOfModule(layout, joint.module))];
    angles.push_back(perturbation.rest_angles_rad[static_cast<size_t>(joint.module) -
                                                  static_cast<size_t>(creature.first_module)]);
  }
  return angles;
}

// Why an evaluation cannot run (a bad genome, config or trial), or "".
std::string WhyNotEvaluable(const Genome& genome, const SimConfig& nominal, int trial) {
  if (const Validity validity = CheckGenome(genome, nominal.Limits(), nominal.controller);
      !validity.ok()) {
    return validity.Message();
  }
  if (const std::string error = SimConfigError(nominal); !error.empty())
    return "sim config: " + error;
  if (trial < 0 || trial >= nominal.trials.count) {
    return fmt::format("trial {} is outside [0, {}) of the sim config's trials.count", trial,
                       nominal.trials.count);
  }
  return "";
}

// Each joint's encoder as the controller reads it at its ticks: the angle
// at the last tick, and the velocity since (Sensors::JointVelocity).
struct Encoders {
  Encoders(const CreatureWorld& world, size_t joints) : angles(joints), velocities(joints, 0.0) {
    for (size_t j = 0; j < joints; ++j)
      angles[j] = world.JointAngle(static_cast<int>(j));
  }
  // At the tick of `step`.
  void Read(const CreatureWorld& world, int step, double time_step_s) {
    const double elapsed_s = (step - tick_step) * time_step_s;
    for (size_t j = 0; j < angles.size(); ++j) {
      const double angle = world.JointAngle(static_cast<int>(j));
      // remainder: the angle may be reported within one turn.
      velocities[j] = elapsed_s > 0 ? std::remainder(angle - angles[j], 2 * M_PI) / elapsed_s : 0.0;
      angles[j] = angle;
    }
    tick_step = step;
  }
  std::vector<double> angles, velocities;
  int tick_step = 0;
};

// The rest phase's hold: each joint turned towards its trial's rest angle.
void HoldTargets(const CreatureWorld& world, const std::vector<double>& rest_angles,
                 double max_velocity, std::vector<double>& targets) {
  for (size_t j = 0; j < rest_angles.size(); ++j) {
    targets[j] = std::clamp(-kHoldGain * (world.JointAngle(static_cast<int>(j)) - rest_angles[j]),
                            -max_velocity, max_velocity);
  }
}

// Sets each motor's target for the next step. In motion the servos'
// position loops make up their lag behind the commands (servo_loop.h); the
// rest phase's hold is a position loop of its own.
void DriveMotors(bool resting, const std::vector<double>& targets, double time_step_s,
                 ServoLoop& servo, CreatureWorld& world) {
  for (size_t j = 0; j < targets.size(); ++j) {
    const int joint = static_cast<int>(j);
    world.SetMotorTarget(
        joint, resting ? targets[j]
                       : servo.Target(joint, targets[j], world.JointAngle(joint), time_step_s));
  }
}

// The world's connector events as the result's (docs/reconfiguration.md),
// with their counts and the pairs of parts welded at the end as metrics.
void RecordWelds(const CreatureLayout& layout, const CreatureWorld& world, const SimConfig& config,
                 int trial, std::vector<Metric>* metrics, std::vector<WeldRecord>* welds) {
  const int rest_steps = config.RestSteps();
  int counts[3] = {0, 0, 0};
  for (const WeldEvent& event : world.WeldEvents()) {
    WeldRecord& w = welds->emplace_back();
    w.trial = trial;
    w.time_s = static_cast<double>(event.step - 1 - rest_steps) * config.time_step_s;
    w.cause = event.cause;
    w.latching = event.latching;
    w.other = event.other;
    w.force_n = event.force_n;
    w.torque_nm = event.torque_nm;
    ++counts[static_cast<int>(event.cause) - 1];  // causes number from 1
  }
  metrics->push_back(
      {"welds_at_end", static_cast<double>(WeldedPartPairs(layout, world.Welds()).size())});
  metrics->push_back({"captures", static_cast<double>(counts[0])});
  metrics->push_back({"releases", static_cast<double>(counts[1])});
  metrics->push_back({"breaks", static_cast<double>(counts[2])});
}

// Every creature's controller at this tick: the motors' targets and, with
// connectors, the latch commands to the world's molecubes (held until the
// next tick).
void Drive(const std::vector<std::unique_ptr<Controller>>& controllers,
           const CreatureLayout& layout, const Sensors& sensors, bool connectors,
           std::vector<double>& targets, std::vector<uint8_t>& latches, CreatureWorld& world) {
  for (size_t c = 0; c < controllers.size(); ++c) {
    const CreatureRange& creature = layout.creatures[c];
    const auto first = static_cast<size_t>(creature.first_joint);
    const auto count = static_cast<size_t>(creature.joint_count);
    // A lone creature's view is the sensors themselves (its first joint is 0).
    const Sensors own = controllers.size() > 1 ? sensors.OfCreature(creature) : sensors;
    controllers[c]->Targets(own, std::span(targets).subspan(first, count));
    if (connectors)
      controllers[c]->Latches(own, std::span(latches).subspan(first, count));
  }
  if (!connectors)
    return;
  for (size_t j = 0; j < latches.size(); ++j)
    world.SetLatch(layout.joints[j].module, latches[j] != 0);
}

// The task's score of the world as it ends, its metrics sorted by name.
void Score(const Task& task, const CreatureLayout& layout, const CreatureWorld& world,
           const SimConfig& config, int trial, EvaluationResult* result) {
  TaskScore score = task.Score(layout, world);
  if (config.connectors.enabled)
    RecordWelds(layout, world, config, trial, &score.metrics, &result->welds);
  std::sort(score.metrics.begin(), score.metrics.end(), [](const Metric& a, const Metric& b) {
    return a.name < b.name;
  });
  result->status = EvalStatus::kOk;
  result->fitness = score.fitness;
  result->metrics = std::move(score.metrics);
}

}  // namespace

PreparedCreature Prepare(const Genome& genome, const SimConfig& config, int trial) {
  const TrialPerturbation perturbation = DrawTrial(config, trial);
  return Build(genome, TrialConfig(config, perturbation), perturbation);
}

EvaluationResult EvaluateTrials(const Genome& genome, const SimConfig& config) {
  std::vector<EvaluationResult> trials;
  for (int k = 0; k < config.trials.count; ++k)
    trials.push_back(Evaluate(genome, config, k));
  return AggregateTrials(std::move(trials), config.trials);
}

EvaluationResult Evaluate(const Genome& genome, const SimConfig& nominal, int trial,
                          const StepObserver& observer) {
  const auto started = std::chrono::steady_clock::now();
  EvaluationResult result;
  auto finish = [&](EvaluationResult r) {
    r.wall_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
            .count();
    return r;
  };
  if (std::string why = WhyNotEvaluable(genome, nominal, trial); !why.empty()) {
    result.status = EvalStatus::kInvalid;
    result.reason = std::move(why);
    return finish(result);
  }

  const TrialPerturbation perturbation = DrawTrial(nominal, trial);
  const SimConfig config = TrialConfig(nominal, perturbation);
  PreparedCreature creature = Build(genome, config, perturbation);
  CreatureWorld& world = *creature.world;
  Task& task = *creature.task;
  const std::vector<Joint>& joints = creature.layout.joints;
  const int rest_steps = config.RestSteps();
  const int total_steps = rest_steps + config.MotionSteps();
  const double max_velocity =
      std::max(1.0, GenesOf(config.controller).MaxTargetVelocity(config.controller));
  const std::vector<std::unique_ptr<Controller>> controllers = MakeControllers(creature, config);
  const std::vector<double> rest_angles = RestAngles(creature.layout, perturbation);
  std::vector<double> targets(joints.size(), 0.0);
  const Eigen::Vector3d gravity_direction = GravityDirection(config);

  // The controller (and the rest phase's hold) runs at its own ticks, each
  // phase's first step and every steps_per_tick after it, and the motors
  // keep its targets in between: a finer physics step moves no tick.
  const int steps_per_tick = config.StepsPerTick();
  const double control_period_s = config.control.PeriodS();
  Encoders encoders(world, joints.size());
  ServoLoop servo(config.motor);
  std::vector<uint8_t> latches(joints.size(), 0);
  for (int step = 0; step < total_steps; ++step) {
    if (step == rest_steps) {
      task.Begin(creature.layout, world);
      std::vector<double> angles(joints.size());
      for (size_t j = 0; j < joints.size(); ++j)
        angles[j] = world.JointAngle(static_cast<int>(j));
      servo.Start(angles);
    }
    const bool resting = step < rest_steps;
    const int phase_step = resting ? step : step - rest_steps;
    if (phase_step % steps_per_tick == 0) {
      encoders.Read(world, step, config.time_step_s);
      if (resting) {
        HoldTargets(world, rest_angles, max_velocity, targets);
      } else {
        const int tick = phase_step / steps_per_tick;  // of the motion phase
        const Sensors sensors(creature.layout, world, gravity_direction, tick * control_period_s,
                              &task, encoders.velocities);
        Drive(controllers, creature.layout, sensors, config.connectors.enabled, targets, latches,
              world);
      }
    }
    DriveMotors(resting, targets, config.time_step_s, servo, world);
    world.Step();
    result.steps = static_cast<uint32_t>(step + 1);
    std::string why = Instability(creature.layout, world, config);
    if (why.empty() && step >= rest_steps)
      why = task.Observe(creature.layout, world);
    if (!why.empty()) {
      result.status = EvalStatus::kUnstable;
      result.reason = fmt::format("step {}: {}", step, why);
      return finish(result);
    }
    if (observer)
      observer(step, world, task);
  }
  if (rest_steps == total_steps)
    task.Begin(creature.layout, world);
  Score(task, creature.layout, world, config, trial, &result);
  return finish(result);
}

}  // namespace molecube::sim
