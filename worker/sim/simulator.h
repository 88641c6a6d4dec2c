// Evaluates one genome: checks it, builds a fresh world, runs the rest
// phase (motors hold angle 0) and the motion phase (the directives drive the
// motors), and scores it. Never throws on a genome: an invalid one is an
// INVALID result, a blown-up simulation an UNSTABLE one. Deterministic: the
// same genome, config and binary give bitwise equal results. Thread-safe
// (each call owns its world).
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

EvaluationResult Evaluate(const Genome& genome, const SimConfig& config,
                          const StepObserver& observer = {});

// The assembled creature in a fresh world, placed on the ground, as
// Evaluate builds it (for the viewer, which steps it itself).
struct PreparedCreature {
  CreatureLayout layout;
  std::unique_ptr<CreatureWorld> world;
};
PreparedCreature Prepare(const Genome& genome, const SimConfig& config);

// The creature's centre of mass (world, m).
Eigen::Vector3d CentreOfMass(const CreatureLayout& layout, const CreatureWorld& world);

}  // namespace molecube::sim
