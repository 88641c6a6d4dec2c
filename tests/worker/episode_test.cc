// The episode a trial runs as (worker/sim/episode.h), and the EXTERNAL
// controller that lets a driver outside the simulator give the commands.
#include "worker/sim/episode.h"

#include <bit>

#include <gtest/gtest.h>

#include "common/controller.h"
#include "common/controllers/external_genes.h"
#include "common/random_creature.h"
#include "master/evolution/experiment_config.h"

namespace molecube::sim {
namespace {

SimConfig Short(const std::string& controller) {
  SimConfig c;
  c.controller = ControllerOfName(controller);
  c.rest_s = 1;
  c.motion_s = 2;
  c.max_modules = 10;
  c.trials.count = 2;
  c.trials.friction_range = 0.05;
  c.trials.rest_angle_deg = 2;
  return c;
}

// The genome's body alone, for an EXTERNAL controller allowed the velocities
// of `config`'s own.
std::pair<Genome, SimConfig> Driven(const Genome& genome, const SimConfig& config) {
  Genome body = genome;
  body.controller = ExternalSpec::kKind;
  for (Module& m : body.modules)
    m.gene.clear();
  SimConfig external = config;
  external.controller = ControllerChoice::Of(
      ExternalSpec{GenesOf(config.controller).MaxTargetVelocity(config.controller)});
  return {body, external};
}

TEST(Episode, TheCommandsOfAControllerGivenFromOutsideGiveItsFitnessBitForBit) {
  for (const std::string controller : {"SINE", "NEURAL", "CPG"}) {
    const SimConfig config = Short(controller);
    RandomCreatureOptions options;
    options.limits = config.Limits();
    options.controller = config.controller;
    Rng rng(35);
    for (int i = 0; i < 6; ++i) {
      const Genome genome = RandomCreature(2 + i, options, rng);
      const int trial = i % 2;
      // The controller's own commands at every motion tick.
      std::vector<std::vector<double>> commands;
      Episode own(genome, config, trial);
      while (!own.ended()) {
        const bool tick = own.InMotion() && own.AtTick();
        if (!own.Step())
          break;
        if (tick)
          commands.push_back(own.Commands());
      }
      const EvaluationResult expected = own.Result();
      EXPECT_EQ(std::bit_cast<uint64_t>(expected.fitness),
                std::bit_cast<uint64_t>(Evaluate(genome, config, trial).fitness));

      const auto [body, external] = Driven(genome, config);
      ASSERT_EQ(WhyNotEvaluable(body, external, trial, /*driven=*/true), "");
      Episode driven(body, external, trial);
      size_t next = 0;
      while (!driven.ended()) {
        if (driven.InMotion() && driven.AtTick())
          driven.SetCommands(commands.at(next++));
        if (!driven.Step())
          break;
      }
      const EvaluationResult got = driven.Result();
      EXPECT_EQ(next, commands.size());
      EXPECT_EQ(got.status, expected.status) << controller << " creature " << i;
      EXPECT_EQ(std::bit_cast<uint64_t>(got.fitness), std::bit_cast<uint64_t>(expected.fitness))
          << controller << " creature " << i << ": " << got.fitness << " vs " << expected.fitness;
    }
  }
}

TEST(Episode, ACommandBeyondTheLimitIsClamped) {
  Rng rng(3);
  const auto [body, external] =
      Driven(RandomCreature(4, RandomCreatureOptions{}, rng), Short("SINE"));
  Episode a(body, external, 0), b(body, external, 0);
  const double limit = external.controller.Get<ExternalSpec>().max_velocity_rad_s;
  while (!a.ended()) {
    if (a.InMotion() && a.AtTick()) {
      a.SetCommands(std::vector<double>(a.layout().joints.size(), 1e9));
      b.SetCommands(std::vector<double>(b.layout().joints.size(), limit));
    }
    const bool sane_a = a.Step(), sane_b = b.Step();
    ASSERT_EQ(sane_a, sane_b);
    if (!sane_a)
      break;
  }
  EXPECT_EQ(a.Commands(), b.Commands());
  EXPECT_EQ(std::bit_cast<uint64_t>(a.Result().fitness),
            std::bit_cast<uint64_t>(b.Result().fitness));
}

TEST(Episode, AnExternalControllerIsRefusedWhereNothingDrivesIt) {
  SimConfig config;
  config.controller = ControllerChoice::Of(ExternalSpec{});
  Rng rng(1);
  Genome body = RandomCreature(3, RandomCreatureOptions{}, rng);
  body.controller = ExternalSpec::kKind;
  for (Module& m : body.modules)
    m.gene.clear();
  const EvaluationResult r = Evaluate(body, config);
  EXPECT_EQ(r.status, EvalStatus::kInvalid);
  EXPECT_NE(r.reason.find("driven from outside"), std::string::npos) << r.reason;
  EXPECT_EQ(WhyNotEvaluable(body, config, 0, /*driven=*/true), "");

  ExperimentConfig experiment;
  experiment.sim = config;
  EXPECT_EQ(ExperimentConfigError(experiment).rfind("sim.controller = \"EXTERNAL\"", 0), 0u)
      << ExperimentConfigError(experiment);
}

}  // namespace
}  // namespace molecube::sim
