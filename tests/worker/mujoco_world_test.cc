// The MUJOCO representation (worker/sim/mujoco/mujoco_world.cc): the same
// creature and controller in MuJoCo, deterministic, on any number of
// threads, and every task or setting it cannot simulate refused by name.
#include <bit>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "common/genome_file.h"
#include "common/random_creature.h"
#include "common/representations/mujoco_spec.h"
#include "common/task_spec.h"
#include "worker/sim/simulator.h"

namespace molecube::sim {
namespace {

SimConfig Mujoco() {
  SimConfig c;
  c.representation = RepresentationChoice::Of(MujocoSpec{});
  c.rest_s = 1;
  c.motion_s = 3;
  return c;
}

Genome Walker() {
  return LoadGenomeFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/walker.pbtxt", 30);
}

TEST(MujocoWorld, IsBuiltWhereTheTestsAre) {
  EXPECT_TRUE(MujocoBuilt());
}

TEST(MujocoWorld, AnEvaluationIsTheSameBitsEveryTimeAndOnEveryThread) {
  SimConfig config = Mujoco();
  config.trials.count = 2;
  config.trials.friction_range = 0.1;
  config.trials.mass_range = 0.1;
  RandomCreatureOptions options;
  options.limits = config.Limits();
  options.controller = config.controller;
  Rng rng(36);
  std::vector<Genome> genomes = {Walker()};
  for (int i = 0; i < 5; ++i)
    genomes.push_back(RandomCreature(3 + 3 * i, options, rng));
  for (const Genome& genome : genomes) {
    const EvaluationResult once = EvaluateTrials(genome, config);
    EXPECT_NE(once.status, EvalStatus::kInvalid) << once.reason;
    EvaluationResult a, b;
    std::thread first([&] {
      a = EvaluateTrials(genome, config);
    });
    std::thread second([&] {
      b = EvaluateTrials(genome, config);
    });
    first.join();
    second.join();
    for (const EvaluationResult* again : {&a, &b}) {
      EXPECT_EQ(std::bit_cast<uint64_t>(again->fitness), std::bit_cast<uint64_t>(once.fitness));
      ASSERT_EQ(again->trials.size(), once.trials.size());
      for (size_t t = 0; t < once.trials.size(); ++t) {
        EXPECT_EQ(std::bit_cast<uint64_t>(again->trials[t].fitness),
                  std::bit_cast<uint64_t>(once.trials[t].fitness));
      }
    }
  }
}

TEST(MujocoWorld, TheWalkerRunsItsWholeEvaluationAndMoves) {
  SimConfig config = Mujoco();
  config.rest_s = 5;
  config.motion_s = 15;
  const EvaluationResult result = EvaluateTrials(Walker(), config);
  ASSERT_EQ(result.status, EvalStatus::kOk) << result.reason;
  EXPECT_EQ(result.steps, 1200u);
  // Its gait in MuJoCo is the cross-engine bench's to compare with Bullet's
  // (docs/cross-engine.md); here it must move.
  EXPECT_TRUE(std::isfinite(result.fitness));
  EXPECT_GT(std::abs(result.fitness), 0.1);
}

TEST(MujocoWorld, WhatItCannotSimulateIsRefusedByName) {
  for (const std::string task : {"PUSH", "TERRAIN", "ASSEMBLE", "BUILD"}) {
    SimConfig config = Mujoco();
    config.task = TaskOfName(task);
    const std::string error = SimConfigError(config);
    EXPECT_NE(error.find("cannot do task " + task), std::string::npos) << task << ": " << error;
  }
  for (const std::string task : {"LOCOMOTION", "DISTANCE", "TARGET"}) {
    SimConfig config = Mujoco();
    config.task = TaskOfName(task);
    EXPECT_EQ(SimConfigError(config), "") << task;
  }
  SimConfig row = Mujoco();
  row.motor.model = MotorModel::kVelocityRow;
  EXPECT_NE(SimConfigError(row).find("DC_SERVO motor only"), std::string::npos);
  SimConfig bouncy = Mujoco();
  bouncy.restitution = 0.5;
  EXPECT_NE(SimConfigError(bouncy).find("restitution 0"), std::string::npos);
  SimConfig soft = Mujoco();
  soft.representation.Get<MujocoSpec>().contact_time_constant_s = 0.001;
  EXPECT_NE(SimConfigError(soft).find("mujoco.contact_time_constant_s"), std::string::npos);
  SimConfig many = Mujoco();
  many.representation.Get<MujocoSpec>().iterations = 0;
  EXPECT_NE(SimConfigError(many).find("mujoco.iterations"), std::string::npos);
}

}  // namespace
}  // namespace molecube::sim
