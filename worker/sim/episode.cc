#include "worker/sim/episode.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/controller.h"
#include "common/controllers/external_genes.h"
#include "common/validity.h"
#include "worker/sim/controllers/external_controller.h"
#include "worker/sim/scene_layout.h"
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

std::string WhyNotEvaluable(const Genome& genome, const SimConfig& nominal, int trial,
                            bool driven) {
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
  if (!driven && nominal.controller.kind() == ExternalSpec::kKind) {
    return "controller EXTERNAL is driven from outside (the Python package's CreatureEnv, "
           "docs/python.md): it has no genes to evaluate";
  }
  return "";
}

PreparedCreature BuildTrial(const Genome& genome, const SimConfig& trial_config,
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

void Episode::Encoders::Start(const CreatureWorld& world, size_t joints) {
  angles.resize(joints);
  velocities.assign(joints, 0.0);
  for (size_t j = 0; j < joints; ++j)
    angles[j] = world.JointAngle(static_cast<int>(j));
}

void Episode::Encoders::Read(const CreatureWorld& world, int step, double time_step_s) {
  const double elapsed_s = (step - tick_step) * time_step_s;
  for (size_t j = 0; j < angles.size(); ++j) {
    const double angle = world.JointAngle(static_cast<int>(j));
    // remainder: the angle may be reported within one turn.
    velocities[j] = elapsed_s > 0 ? std::remainder(angle - angles[j], 2 * M_PI) / elapsed_s : 0.0;
    angles[j] = angle;
  }
  tick_step = step;
}

Episode::Episode(const Genome& genome, const SimConfig& nominal, int trial)
    : trial_(trial),
      perturbation_(DrawTrial(nominal, trial)),
      config_(TrialConfig(nominal, perturbation_)),
      creature_(BuildTrial(genome, config_, perturbation_)),
      external_(config_.controller.kind() == ExternalSpec::kKind),
      rest_steps_(config_.RestSteps()),
      total_steps_(rest_steps_ + config_.MotionSteps()),
      // The controller (and the rest phase's hold) runs at its own ticks,
      // each phase's first step and every steps_per_tick after it, and the
      // motors keep its targets in between: a finer physics step moves no tick.
      steps_per_tick_(config_.StepsPerTick()),
      max_velocity_(
          std::max(1.0, GenesOf(config_.controller).MaxTargetVelocity(config_.controller))),
      control_period_s_(config_.control.PeriodS()),
      rest_angles_(RestAngles(creature_.layout, perturbation_)),
      targets_(creature_.layout.joints.size(), 0.0),
      gravity_direction_(GravityDirection(config_)),
      servo_(config_.motor),
      latches_(creature_.layout.joints.size(), 0),
      ended_(total_steps_ == 0) {
  controllers_ = MakeControllers(creature_, config_);
  encoders_.Start(*creature_.world, creature_.layout.joints.size());
}

bool Episode::AtTick() const {
  const int phase_step = step_ < rest_steps_ ? step_ : step_ - rest_steps_;
  return phase_step % steps_per_tick_ == 0;
}

void Episode::SetCommands(std::span<const double> velocities, std::span<const uint8_t> latches) {
  MOLECUBE_CHECK(external_, "SetCommands needs an EXTERNAL controller, not {}",
                 config_.controller.kind());
  MOLECUBE_CHECK(velocities.size() == targets_.size(), "{} commands for {} joints",
                 velocities.size(), targets_.size());
  MOLECUBE_CHECK(latches.empty() || latches.size() == targets_.size(),
                 "{} latch commands for {} joints", latches.size(), targets_.size());
  // Each creature of the scene its own joints' (a lone creature's are all).
  for (size_t c = 0; c < controllers_.size(); ++c) {
    const CreatureRange& creature = creature_.layout.creatures[c];
    const auto first = static_cast<size_t>(creature.first_joint);
    const auto count = static_cast<size_t>(creature.joint_count);
    static_cast<ExternalController&>(*controllers_[c])
        .Set(velocities.subspan(first, count),
             latches.empty() ? latches : latches.subspan(first, count));
  }
}

void Episode::PeekSensors(const std::function<void(const Sensors&)>& read) const {
  Encoders encoders = encoders_;
  encoders.Read(*creature_.world, step_, config_.time_step_s);
  const int tick = InMotion() ? (step_ - rest_steps_) / steps_per_tick_ : 0;
  const Sensors sensors(creature_.layout, *creature_.world, gravity_direction_,
                        tick * control_period_s_, creature_.task.get(), encoders.velocities);
  read(sensors);
}

double Episode::ScoreSoFar() const {
  return InMotion() && step_ > rest_steps_ ? creature_.task->ScoreSoFar(creature_.layout, world())
                                           : 0.0;
}

void Episode::Tick(bool resting, int phase_step) {
  CreatureWorld& world = *creature_.world;
  encoders_.Read(world, step_, config_.time_step_s);
  if (resting) {
    HoldTargets(world, rest_angles_, max_velocity_, targets_);
    return;
  }
  const int tick = phase_step / steps_per_tick_;  // of the motion phase
  const Sensors sensors(creature_.layout, world, gravity_direction_, tick * control_period_s_,
                        creature_.task.get(), encoders_.velocities);
  Drive(controllers_, creature_.layout, sensors, config_.connectors.enabled, targets_, latches_,
        world);
}

bool Episode::Step() {
  MOLECUBE_CHECK(!ended_, "the episode has ended");
  CreatureWorld& world = *creature_.world;
  Task& task = *creature_.task;
  if (step_ == rest_steps_) {
    task.Begin(creature_.layout, world);
    std::vector<double> angles(creature_.layout.joints.size());
    for (size_t j = 0; j < angles.size(); ++j)
      angles[j] = world.JointAngle(static_cast<int>(j));
    servo_.Start(angles);
  }
  const bool resting = step_ < rest_steps_;
  const int phase_step = resting ? step_ : step_ - rest_steps_;
  if (phase_step % steps_per_tick_ == 0)
    Tick(resting, phase_step);
  DriveMotors(resting, targets_, config_.time_step_s, servo_, world);
  world.Step();
  steps_simulated_ = static_cast<uint32_t>(step_ + 1);
  std::string why = Instability(creature_.layout, world, config_);
  if (why.empty() && step_ >= rest_steps_)
    why = task.Observe(creature_.layout, world);
  if (!why.empty()) {
    unstable_ = fmt::format("step {}: {}", step_, why);
    ended_ = true;
    return false;
  }
  ++step_;
  ended_ = step_ == total_steps_;
  return true;
}

EvaluationResult Episode::Result() {
  MOLECUBE_CHECK(ended_, "the episode has not ended");
  EvaluationResult result;
  result.steps = steps_simulated_;
  if (!unstable_.empty()) {
    result.status = EvalStatus::kUnstable;
    result.reason = unstable_;
    return result;
  }
  if (rest_steps_ == total_steps_)
    creature_.task->Begin(creature_.layout, *creature_.world);
  Score(*creature_.task, creature_.layout, *creature_.world, config_, trial_, &result);
  return result;
}

}  // namespace molecube::sim
