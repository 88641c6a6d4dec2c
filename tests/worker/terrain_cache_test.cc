// The ROUGH terrain's cache (worker/sim/terrain_cache.h): one build per
// process for each set of settings, whichever of them changes; what it
// hands out is, bit for bit, the heightfield a build gives; evaluations
// on it score as on a fresh build; and threads that ask at once share one.
#include "worker/sim/terrain_cache.h"

#include <bit>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/genome_file.h"
#include "common/rng.h"
#include "worker/sim/simulator.h"

namespace molecube::sim {
namespace {

// Seeds no other test of this process uses, so each test counts its own builds.
constexpr uint64_t kSeed = 0x7e44a1ce'0000'0000ULL;

SimConfig RoughTask(uint64_t seed) {
  SimConfig config;
  config.task = TaskOfName("TERRAIN");
  config.task.Get<TerrainSpec>().kind = TerrainKind::kRough;
  config.task.Get<TerrainSpec>().seed = seed;
  config.task.Get<TerrainSpec>().roughness_modules = 0.5;
  config.rest_s = 0.5;
  config.motion_s = 1.5;
  return config;
}

Genome Walker() {
  return LoadGenomeFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/walker.pbtxt", 30);
}

uint64_t Bits(double value) {
  return std::bit_cast<uint64_t>(value);
}

TEST(TerrainCache, EvaluationsWithTheSameSettingsBuildTheTerrainOnce) {
  const Genome walker = Walker();
  const SimConfig config = RoughTask(kSeed + 1);
  const int64_t before = RoughTerrainBuilds();
  // The first evaluation builds the heightfield as an uncached one did; the
  // second finds it: the same fitness, bit for bit.
  const EvaluationResult built = Evaluate(walker, config);
  EXPECT_EQ(RoughTerrainBuilds(), before + 1);
  const EvaluationResult cached = Evaluate(walker, config);
  EXPECT_EQ(RoughTerrainBuilds(), before + 1);
  ASSERT_EQ(built.status, EvalStatus::kOk) << built.reason;
  EXPECT_EQ(Bits(cached.fitness), Bits(built.fitness));
  // A trial changes the physics, not the ground: still one build.
  SimConfig trials = config;
  trials.trials.count = 3;
  trials.trials.tilt_deg = 1;
  EXPECT_EQ(EvaluateTrials(walker, trials).status, EvalStatus::kOk);
  EXPECT_EQ(RoughTerrainBuilds(), before + 1);
  // Other settings: another build.
  const EvaluationResult other = Evaluate(walker, RoughTask(kSeed + 2));
  EXPECT_EQ(RoughTerrainBuilds(), before + 2);
  EXPECT_NE(Bits(other.fitness), Bits(built.fitness));
}

TEST(TerrainCache, EverySettingOfTheHeightfieldIsPartOfItsKey) {
  const TerrainSpec base = RoughTask(kSeed + 3).task.Get<TerrainSpec>();
  const double size = 0.1;
  const std::vector<std::pair<TerrainSpec, double>> variants = [&] {
    std::vector<std::pair<TerrainSpec, double>> v(5, {base, size});
    v[1].first.seed += 1;
    v[2].first.roughness_modules = 0.75;
    v[3].first.cell_modules = 0.5;
    v[4].first.extent_modules = 20;
    return v;
  }();
  const int64_t before = RoughTerrainBuilds();
  std::vector<std::shared_ptr<const RoughTerrain>> terrains;
  for (const auto& [spec, module_size] : variants)
    terrains.push_back(SharedRoughTerrain(spec, module_size));
  terrains.push_back(SharedRoughTerrain(base, 0.12));  // another module size
  EXPECT_EQ(RoughTerrainBuilds(), before + 6);
  // Settings that do not shape the heightfield share it (the latest: six
  // are more than the cache keeps).
  TerrainSpec steps_settings = base;
  steps_settings.step_count = 3;
  steps_settings.step_height_modules = 1;
  EXPECT_EQ(SharedRoughTerrain(steps_settings, 0.12), terrains.back());
  EXPECT_EQ(RoughTerrainBuilds(), before + 6);
  // What the cache hands out is what a build gives, bit for bit.
  Rng rng(5);
  for (size_t k = 0; k < variants.size(); ++k) {
    const RoughTerrain fresh(variants[k].first, variants[k].second);
    EXPECT_EQ(Bits(terrains[k]->MaxHeight()), Bits(fresh.MaxHeight()));
    for (int i = 0; i < 200; ++i) {
      const double x = 6 * rng.UniformReal() - 3, y = 6 * rng.UniformReal() - 3;
      EXPECT_EQ(Bits(terrains[k]->Height(x, y)), Bits(fresh.Height(x, y))) << k;
      EXPECT_EQ(terrains[k]->Normal(x, y), fresh.Normal(x, y)) << k;
    }
  }
}

TEST(TerrainCache, KeepsTheMostRecentlyUsedWithinItsBound) {
  const TerrainSpec base = RoughTask(kSeed + 100).task.Get<TerrainSpec>();
  auto with_seed = [&](uint64_t seed) {
    TerrainSpec spec = base;
    spec.seed = seed;
    return SharedRoughTerrain(spec, 0.1);
  };
  const int64_t before = RoughTerrainBuilds();
  const std::shared_ptr<const RoughTerrain> first = with_seed(kSeed + 100);
  for (int k = 1; k < kRoughTerrainCacheSize; ++k)
    with_seed(kSeed + 100 + k);
  EXPECT_EQ(with_seed(kSeed + 100), first);  // used again: now the most recent
  with_seed(kSeed + 200);                    // drops the least recently used, seed + 101
  EXPECT_EQ(RoughTerrainBuilds(), before + kRoughTerrainCacheSize + 1);
  EXPECT_EQ(with_seed(kSeed + 100), first);
  EXPECT_EQ(RoughTerrainBuilds(), before + kRoughTerrainCacheSize + 1);
  with_seed(kSeed + 101);  // dropped: built again
  EXPECT_EQ(RoughTerrainBuilds(), before + kRoughTerrainCacheSize + 2);
}

TEST(TerrainCache, ThreadsAskingAtOnceShareOneBuild) {
  const TerrainSpec spec = RoughTask(kSeed + 300).task.Get<TerrainSpec>();
  const int64_t before = RoughTerrainBuilds();
  std::vector<std::shared_ptr<const RoughTerrain>> got(8);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < got.size(); ++t)
    threads.emplace_back([&, t] {
      got[t] = SharedRoughTerrain(spec, 0.1);
    });
  for (std::thread& t : threads)
    t.join();
  EXPECT_EQ(RoughTerrainBuilds(), before + 1);
  for (const auto& terrain : got)
    EXPECT_EQ(terrain, got.front());
}

}  // namespace
}  // namespace molecube::sim
