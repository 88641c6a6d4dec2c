// Evaluates one genome: checks it, builds a fresh world on the task's ground
// (worker/sim/task.h), runs the rest phase (motors hold angle 0, or the
// trial's rest angles) and the motion phase (the controller drives the
// motors: worker/sim/controller.h), and lets the task score it. Never throws on
// a genome: an invalid one is an INVALID result, a blown-up simulation an UNSTABLE one.
// Deterministic: the same genome, config and binary give bitwise equal results. Thread-safe (each
// call owns its world).
#pragma once

#include <functional>

#include "common/evaluation.h"
#include "common/genome.h"
#include "common/sim_config.h"
#include "worker/sim/creature_world.h"
#include "worker/sim/task.h"

namespace molecube::sim {

// Called after every step with the step index (0-based, rest and motion
// together), the world and the task, for viewers and tests. May be empty.
using StepObserver = std::function<void(int step, const CreatureWorld& world, const Task& task)>;

// One trial (SimConfig::trials; 0 is the nominal physics) of the genome's
// evaluation. A trial outside [0, trials.count) is INVALID.
EvaluationResult Evaluate(const Genome& genome, const SimConfig& config, int trial = 0,
                          const StepObserver& observer = {});

// Every trial, one after the other, and their aggregate (common/trials.h):
// the fitness a run gives the genome.
EvaluationResult EvaluateTrials(const Genome& genome, const SimConfig& config);

// The assembled creature of a trial in a fresh world, placed on the task's
// ground, as Evaluate builds it (for the viewer), with the task. The task's
// bodies come at the end of the rest phase (Task::Begin). Precondition: the
// genome is valid.
struct PreparedCreature {
  // The scene's creatures (Task::SceneGenomes): one, or several as one
  // layout (scene_layout.h), with each one's own layout beside it.
  std::vector<Genome> genomes;
  CreatureLayout layout;
  std::vector<CreatureLayout> own_layouts;  // empty for a lone creature
  const CreatureLayout& OwnLayout(size_t creature) const {
    return own_layouts.empty() ? layout : own_layouts[creature];
  }
  std::shared_ptr<const GroundSurface> ground;  // the task's; null: the plane z = 0
  std::unique_ptr<CreatureWorld> world;         // (goes before the ground it points at)
  std::unique_ptr<Task> task;
};
PreparedCreature Prepare(const Genome& genome, const SimConfig& config, int trial = 0);

}  // namespace molecube::sim
