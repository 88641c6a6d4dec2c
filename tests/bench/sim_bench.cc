// Simulation cost: ms of one core per 20 s evaluation (world construction
// included) for random creatures of 8, 16 and 30 modules, with and without
// self-collision. Not a test: run
//   build/tests/bench/sim_bench
// The creatures come from a fixed seed, so every run measures the same work.
#include <vector>

#include <benchmark/benchmark.h>

#include "common/random_creature.h"
#include "common/representations/articulated_spec.h"
#include "common/representations/rigid_groups_spec.h"
#include "worker/sim/simulator.h"

namespace {

using molecube::Genome;
using molecube::SimConfig;

std::vector<Genome> Creatures(int modules) {
  molecube::RandomCreatureOptions options;
  molecube::Rng rng = molecube::Rng::ForStream(2026, static_cast<uint64_t>(modules));
  std::vector<Genome> genomes;
  for (int i = 0; i < 8; ++i)
    genomes.push_back(molecube::RandomCreature(modules, options, rng));
  return genomes;
}

void Evaluate(benchmark::State& state, molecube::RepresentationChoice representation,
              bool self_collision) {
  const std::vector<Genome> genomes = Creatures(static_cast<int>(state.range(0)));
  SimConfig config;
  config.representation = representation;
  config.self_collision = self_collision;
  size_t next = 0;
  int64_t steps = 0;
  for (auto _ : state) {
    const molecube::EvaluationResult r =
        molecube::sim::Evaluate(genomes[next++ % genomes.size()], config);
    steps += r.steps;
    benchmark::DoNotOptimize(r.fitness);
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

void RigidGroups(benchmark::State& state) {
  Evaluate(state, molecube::RepresentationChoice::Of(molecube::RigidGroupsSpec{}), true);
}
void RigidGroupsNoSelfCollision(benchmark::State& state) {
  Evaluate(state, molecube::RepresentationChoice::Of(molecube::RigidGroupsSpec{}), false);
}

}  // namespace

BENCHMARK(RigidGroups)->Arg(8)->Arg(16)->Arg(30)->Unit(benchmark::kMillisecond)->MinTime(3);
BENCHMARK(RigidGroupsNoSelfCollision)
    ->Arg(8)
    ->Arg(16)
    ->Arg(30)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2);
BENCHMARK_MAIN();
