// Evaluates one genome: checks it, builds a fresh world, runs the rest
// phase (motors hold angle 0, or the trial's rest angles) and the motion
// phase (the controller drives the motors: worker/sim/controller.h), and scores it. Never throws on
// a genome: an invalid one is an INVALID result, a blown-up simulation an UNSTABLE one.
// Deterministic: the same genome, config and binary give bitwise equal results. Thread-safe (each
// call owns its world).
#pragma once

#include <functional>

#include "common/evaluation.h"
#include "common/genome.h"
#include "common/sim_config.h"
#include "worker/sim/creature_world.h"

namespace molecube::sim {

// Called after every step with the step index (0-based, rest and motion
// together) and the world, for viewers and tests. May be empty.
using StepObserver = std::function<void(int step, const CreatureWorld& world)>;

// One trial (SimConfig::trials; 0 is the nominal physics) of the genome's
// evaluation. A trial outside [0, trials.count) is INVALID.
EvaluationResult Evaluate(const Genome& genome, const SimConfig& config, int trial = 0,
                          const StepObserver& observer = {});

// Every trial, one after the other, and their aggregate (common/trials.h):
// the fitness a run gives the genome.
EvaluationResult EvaluateTrials(const Genome& genome, const SimConfig& config);

// The assembled creature of a trial in a fresh world, placed on the ground,
// as Evaluate builds it (for the viewer). Precondition: the genome is valid.
struct PreparedCreature {
  CreatureLayout layout;
  std::unique_ptr<CreatureWorld> world;
};
PreparedCreature Prepare(const Genome& genome, const SimConfig& config, int trial = 0);

// The creature's centre of mass (world, m).
Eigen::Vector3d CentreOfMass(const CreatureLayout& layout, const CreatureWorld& world);

}  // namespace molecube::sim
